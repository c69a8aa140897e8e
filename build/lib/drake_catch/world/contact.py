"""Whether Piglet touches anything: a contact sensor on SceneGraph's geometry queries.

The cell uses point contact only, so Piglet is in contact exactly when one of its
collision geometries penetrates another geometry that collision filters allow: the
point pairs MultibodyPlant turns into contact forces. Asking SceneGraph for those pairs
is a broad-phase query; asking the discrete plant for its contact results instead would
solve the step's contact problem again at every reading.
"""

from __future__ import annotations

from pydrake.common.value import AbstractValue
from pydrake.geometry import QueryObject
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
    """Input `query_object`; output `in_contact` (1.0 while the body touches anything)."""

    def __init__(self, geometry_ids):
        super().__init__()
        self._ids = frozenset(geometry_ids)
        self._query = self.DeclareAbstractInputPort("query_object",
                                                    AbstractValue.Make(QueryObject()))
        self.DeclareVectorOutputPort("in_contact", 1, self._calc_in_contact)

    def _calc_in_contact(self, context, output: BasicVector) -> None:
        pairs = self._query.Eval(context).ComputePointPairPenetration()
        touching = any(pair.id_A in self._ids or pair.id_B in self._ids for pair in pairs)
        output.SetAtIndex(0, 1.0 if touching else 0.0)
