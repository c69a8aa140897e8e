"""Whether Piglet touches anything: read from the plant's own contact results.

The cell uses point contact only, so Piglet is in contact exactly when one of the
point pairs MultibodyPlant turns into contact forces involves it. The plant computes
those pairs for its step anyway (its output ports are evaluated from the current state,
not sampled), so reading its contact results costs no second geometry query.
"""

from __future__ import annotations

from pydrake.common.value import AbstractValue
from pydrake.multibody.plant import ContactResults
from pydrake.systems.framework import BasicVector, LeafSystem


def body_in_contact(contacts: ContactResults, body_index: int) -> bool:
    """Whether any point contact pair of the plant's contact results involves the body."""
    for i in range(contacts.num_point_pair_contacts()):
        info = contacts.point_pair_contact_info(i)
        if body_index in (int(info.bodyA_index()), int(info.bodyB_index())):
            return True
    return False


class ContactSensor(LeafSystem):
    """Whether one body touches anything, from the plant's contact results.

    Input `contact_results`; output `in_contact`, 1.0 while the body touches anything.
    """

    def __init__(self, body_index):
        super().__init__()
        self._body = int(body_index)
        self._contacts = self.DeclareAbstractInputPort(
            "contact_results", AbstractValue.Make(ContactResults()))
        self.DeclareVectorOutputPort("in_contact", 1, self._calc_in_contact)

    def _calc_in_contact(self, context, output: BasicVector) -> None:
        touching = body_in_contact(self._contacts.Eval(context), self._body)
        output.SetAtIndex(0, 1.0 if touching else 0.0)
