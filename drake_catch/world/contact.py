"""Reading the plant's contact results (the cell uses point contact only)."""

from __future__ import annotations

from pydrake.multibody.plant import ContactResults


def body_in_contact(contacts: ContactResults, body_index: int) -> bool:
    """Whether any point contact pair involves the body."""
    for i in range(contacts.num_point_pair_contacts()):
        info = contacts.point_pair_contact_info(i)
        if body_index in (int(info.bodyA_index()), int(info.bodyB_index())):
            return True
    return False
