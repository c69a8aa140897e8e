"""Seeds of the per-throw random draws, carried as an abstract parameter of the context.

Every system that draws random numbers declares a `seed` parameter (set per throw by the
cell) and derives each draw's generator from (its own salt, seed, event index). So a
draw never depends on what ran before it, and a throw is reproducible from its seed.
"""

from __future__ import annotations

import zlib

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem


class SeededSystem(LeafSystem):
    """A LeafSystem with a per-throw `seed` parameter and reproducible generators."""

    def __init__(self, salt: str):
        super().__init__()
        self._salt = zlib.crc32(salt.encode())
        self._seed_index = self.DeclareAbstractParameter(AbstractValue.Make(0))

    def set_seed(self, context, seed: int) -> None:
        context.get_mutable_abstract_parameter(int(self._seed_index)).set_value(int(seed))

    def seed(self, context) -> int:
        return context.get_abstract_parameter(int(self._seed_index)).get_value()

    def generator(self, context, event_index: int) -> np.random.Generator:
        return np.random.default_rng([self._salt, self.seed(context), int(event_index)])


def seed_all(diagram, root_context, seed: int) -> None:
    """Gives every SeededSystem of the diagram the same throw seed."""
    for system in diagram.GetSystems():
        if isinstance(system, SeededSystem):
            system.set_seed(system.GetMyMutableContextFromRoot(root_context), seed)
