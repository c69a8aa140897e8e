"""The real cell's guard on the Panda's commands (`PandaGuardConfig`, ours)."""

# No `from __future__ import annotations`: yaml_load_typed reads the field types.
from dataclasses import dataclass

from drake_catch.scenario.errors import require, require_positive


@dataclass
class PandaGuardConfig:
    """What the catcher checks before and while it commands a real Panda.

    Franka's own limits (drake_catch.franka_limits) are always applied; `limit_fraction`
    only tightens them, for the slow first throws of a cell's bring-up.
    """

    # A status older than this stops the arm: the driver publishes one a millisecond,
    # so 5 ms is five in a row lost (libfranka itself tolerates 3 lost packets) [s].
    status_timeout_s: float = 0.005
    # Compute and log the commands, never send them.
    dry_run: bool = False
    # The share of Franka's velocity, acceleration and jerk limits the commands keep to.
    limit_fraction: float = 1.0

    def validate(self, where: str, key: str = "panda_guard") -> None:
        """Its timeout and its share of the limits (`key` prefixes the names, if given)."""
        prefix = f"{key}." if key else ""
        require_positive({f"{prefix}status_timeout_s": self.status_timeout_s}, where)
        require(0.0 < self.limit_fraction <= 1.0, where, f"{prefix}limit_fraction",
                "a share in (0, 1]", self.limit_fraction)
