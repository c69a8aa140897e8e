"""How the diagram is simulated (`simulation`) and recorded (`playback`)."""

# No `from __future__ import annotations`: yaml_load_typed reads the field types.
from dataclasses import dataclass

from drake_catch.scenario.errors import require, require_choice, require_positive

CONTACT_APPROXIMATIONS = ("sap", "lagged", "similar", "tamsi")


@dataclass
class SimulationConfig:
    """The plant's discrete solver: the two keys of Drake's MultibodyPlantConfig we set.

    world.cell_world builds Drake's MultibodyPlantConfig from them, in that one place.
    The scenario does not hold a MultibodyPlantConfig itself: in pydrake 1.51 it has no
    equality and cannot be pickled, and scenarios are compared (a compare's entries,
    reused records) and copied.
    """

    # 1 ms: the Panda's control period, and SAP holds the toy at this step.
    time_step_s: float = 0.001
    # Drake's discrete contact approximation: sap, lagged, similar or tamsi.
    contact_approximation: str = "lagged"

    def validate(self, where: str, key: str = "simulation") -> None:
        """A positive step of at most 2 ms and one of Drake's contact approximations."""
        require_positive({f"{key}.time_step_s": self.time_step_s}, where)
        require(self.time_step_s <= 0.002, where, f"{key}.time_step_s",
                "at most 0.002 s (contact with the basket needs a short step)",
                self.time_step_s)
        require_choice(self.contact_approximation, CONTACT_APPROXIMATIONS, where,
                       f"{key}.contact_approximation")


@dataclass
class PlaybackConfig:
    """The Meshcat recording."""

    frames_per_second: float = 60.0
    # Breadcrumbs of Piglet's trace per second.
    trace_hz: float = 40.0

    def validate(self, where: str, key: str = "playback") -> None:
        """Positive rates."""
        require_positive({f"{key}.frames_per_second": self.frames_per_second,
                          f"{key}.trace_hz": self.trace_hz}, where)
