"""The thrower (`throw`) and the air it throws through (`aerodynamics`)."""

# No `from __future__ import annotations`: yaml_load_typed reads the field types.
import dataclasses
import math
from dataclasses import dataclass, field

from drake_catch.scenario.errors import require, require_non_negative, require_positive

# Throwing distances the 9 m cell can hold [m] (release point to interception plane).
MIN_DISTANCE_M = 1.5
MAX_DISTANCE_M = 7.0


def validate_distance(distance_m: float, where: str, key: str) -> None:
    """A throwing distance the cell can hold."""
    require(
        math.isfinite(distance_m) and MIN_DISTANCE_M <= distance_m <= MAX_DISTANCE_M,
        where, key, f"a distance from {MIN_DISTANCE_M} to {MAX_DISTANCE_M} m "
        "(the cell is 9 m long)", distance_m)


@dataclass
class FlightTimeQuantiles:
    """The paper's Table I: measured times of flight at one throwing distance."""

    distance_m: float = 0.0
    min_s: float = 0.0
    median_s: float = 0.0
    max_s: float = 0.0


def _paper_flight_times() -> list[FlightTimeQuantiles]:
    return [
        FlightTimeQuantiles(distance_m=5.12, min_s=0.815, median_s=0.974, max_s=1.062),
        FlightTimeQuantiles(distance_m=6.70, min_s=1.135, median_s=1.206, max_s=1.292),
    ]


@dataclass
class ThrowConfig:
    """How a person aiming at the basket releases Piglet.

    distance_m is the depth from the release point to the interception plane. The
    thrower picks a time of flight from `flight_times` and an aim point scattered
    around the basket's home, then launches the velocity that reaches that point at
    that time under gravity and drag.
    """

    # The paper's two throwing distances [m].
    distances_m: list[float] = field(default_factory=lambda: [5.12, 6.70])
    # Underarm release height in the paper frame (Y; 1.05 m above the floor), spread.
    release_y_m: float = -0.05
    release_y_std_m: float = 0.05
    # Lateral release position (X) spread of a person standing on a mark [m].
    release_x_std_m: float = 0.05
    # Aim scatter of the plane crossings around the basket's home [m]. 2 sigma = 20 cm,
    # the travel the paper gives the arm in a 5.12 m throw; truncated at 2.5 sigma.
    aim_x_std_m: float = 0.10
    aim_y_std_m: float = 0.08
    aim_truncation_sigma: float = 2.5
    # Tumbling of a thrown plush toy: log-normal rate, median about 1.6 rev/s.
    spin_median_rad_s: float = 10.0
    spin_log_std: float = 0.5
    flight_times: list[FlightTimeQuantiles] = field(default_factory=_paper_flight_times)
    # What is thrown: piglet (the paper's), tennis_ball or foam_ball (scenario/objects.py).
    # In a scenario file it also sets the defaults of the object's drag
    # (aerodynamics), colour range (perception.hsv_*) and surface offset
    # (predictor.ekf.camera_surface_offset_m); in Python, use Scenario.for_object.
    object: str = "piglet"



    def validate(self, where: str, key: str = "throw") -> None:
        """Distances the cell holds, spreads >= 0, and Table I's rows in order."""
        require(len(self.distances_m) > 0, where, f"{key}.distances_m",
                "at least one distance", self.distances_m)
        for d in self.distances_m:
            validate_distance(d, where, f"{key}.distances_m")
        require_non_negative({f"{key}.{name}": getattr(self, name) for name in (
            "release_y_std_m", "release_x_std_m", "aim_x_std_m", "aim_y_std_m",
            "spin_median_rad_s", "spin_log_std")}, where)
        require(self.aim_truncation_sigma > 0, where, f"{key}.aim_truncation_sigma",
                "a positive number", self.aim_truncation_sigma)
        require(len(self.flight_times) > 0, where, f"{key}.flight_times",
                "at least one row", self.flight_times)
        for row in self.flight_times:
            require(0 < row.min_s <= row.median_s <= row.max_s, where, f"{key}.flight_times",
                    "0 < min_s <= median_s <= max_s", dataclasses.asdict(row))


@dataclass
class AerodynamicsConfig:
    """Quadratic drag F = -1/2 rho Cd A |v| v (docs/sources.md, "A thrown plush toy")."""

    # Air at 20 C, sea level [kg/m^3].
    air_density_kg_m3: float = 1.2
    # Fuzzy tumbling body: 0.8-1.2 is plausible (sphere 0.45, flat plate 1.28).
    drag_coefficient: float = 1.0
    # Mean projected area of the tumbling toy [m^2] (docs/sources.md calc uses 0.015).
    reference_area_m2: float = 0.015


    def validate(self, where: str, key: str = "aerodynamics") -> None:
        """Density and area positive, Cd at least 0."""
        require_positive({f"{key}.air_density_kg_m3": self.air_density_kg_m3,
                          f"{key}.reference_area_m2": self.reference_area_m2}, where)
        require_non_negative({f"{key}.drag_coefficient": self.drag_coefficient}, where)
