"""The robot's section (`robot`): where the basket waits and how it is mounted."""

# No `from __future__ import annotations`: yaml_load_typed reads the field types.
import math
from dataclasses import dataclass, field

from drake_catch.frames import GRAVITY_M_S2
from drake_catch.scenario.errors import require, require_choice

# Franka's Cartesian translational acceleration limit [m/s^2].
FRANKA_MAX_ACCELERATION_M_S2 = 13.0
# The sprung basket's cup and carriage, as in models/basket_sprung.sdf [kg].
SPRUNG_MOVING_MASS_KG = 0.2


@dataclass(frozen=True)
class FoamPadSpec:
    """A foam pad as bought: its size and density (docs/sources.md).

    Its contact physics (stiffness, damping) is drake_catch/world/foam_pad.py's; the
    scenario needs only its mass, which the sprung mount's preload must hold.
    """

    thickness_m: float = 0.06
    # Memory foam for toppers and comfort layers: 48-72 kg/m^3 (3-4.5 lb/ft^3).
    density_kg_m3: float = 64.0
    radius_m: float = 0.075  # it fills the cup's bottom (drake_catch/world/model_files.py)

    @property
    def mass_kg(self) -> float:
        return self.density_kg_m3 * math.pi * self.radius_m ** 2 * self.thickness_m


# The pad `robot.basket_mount.pad: memory_foam` names.
MEMORY_FOAM_PAD = FoamPadSpec()


def sprung_moving_mass_kg(pad: str) -> float:
    """The sprung cup and carriage, with the pad if there is one [kg]."""
    if pad == "none":
        return SPRUNG_MOVING_MASS_KG
    return SPRUNG_MOVING_MASS_KG + MEMORY_FOAM_PAD.mass_kg


def min_mount_preload_n(pad: str) -> float:
    """The preload that holds the cup at its stop against its weight and Franka's 13 m/s^2."""
    return sprung_moving_mass_kg(pad) * (GRAVITY_M_S2 + FRANKA_MAX_ACCELERATION_M_S2)


POSTURES = ("centred", "agile")
BASKET_MOUNTS = ("rigid", "sprung")
BASKET_PADS = ("none", "memory_foam")


@dataclass
class BasketMountConfig:
    """How the cup sits on the flange: sprung (ours, the default) or rigid (the paper's).

    Rigid, every catch's impact (150-330 N) breaks Franka's 40 N reflex threshold; on
    the tuning block the sprung cup caught more (oracle 40 against 39, colour + EKF 35
    against 31 of 39) and no catch broke a threshold.

    Sprung: the cup's carriage slides 8 cm along the cup's axis on a rail, pressed
    against a stop by a spring with this preload, with a damper; across the axis the
    cup floats on the carriage on springs and dampers (drake_catch/world/basket_mount.py).
    """

    kind: str = "sprung"
    # Along the axis: the rail's spring [N/m], its preload at the stop [N], its damper.
    stiffness_n_per_m: float = 100.0
    preload_n: float = 5.0
    damping_n_s_per_m: float = 8.0
    # Its return (rebound) damping, stiffer, so that the carriage does not strike the
    # stop on its way back [N s/m].
    rebound_damping_n_s_per_m: float = 40.0
    # Across the axis: the cup on the carriage [N/m], [N s/m].
    lateral_stiffness_n_per_m: float = 300.0
    lateral_damping_n_s_per_m: float = 8.0
    # What lines the cup's bottom: nothing (the paper's bare cup) or memory_foam (ours,
    # drake_catch/world/foam_pad.py: a 6 cm pad that keeps a tennis ball in; the wall
    # is 6 cm taller, the cup 68 g heavier, so the sprung mount's preload must be too).
    pad: str = "none"



    def validate(self, where: str, key: str = "robot.basket_mount") -> None:
        """Kinds, positive springs, dampers >= 0, and a preload that holds the cup."""
        require_choice(self.kind, BASKET_MOUNTS, where, f"{key}.kind")
        require_choice(self.pad, BASKET_PADS, where, f"{key}.pad")
        for name in ("stiffness_n_per_m", "lateral_stiffness_n_per_m"):
            value = getattr(self, name)
            require(math.isfinite(value) and value > 0, where, f"{key}.{name}",
                    "a positive number", value)
        for name in ("damping_n_s_per_m", "rebound_damping_n_s_per_m",
                     "lateral_damping_n_s_per_m"):
            value = getattr(self, name)
            require(math.isfinite(value) and value >= 0, where, f"{key}.{name}",
                    "a number >= 0", value)
        require(self.rebound_damping_n_s_per_m >= self.damping_n_s_per_m, where,
                f"{key}.rebound_damping_n_s_per_m",
                f"at least {key}.damping_n_s_per_m ({self.damping_n_s_per_m})",
                self.rebound_damping_n_s_per_m)
        moving_kg, least_n = sprung_moving_mass_kg(self.pad), min_mount_preload_n(self.pad)
        require(self.kind != "sprung" or (math.isfinite(self.preload_n)
                                          and self.preload_n >= least_n), where,
                f"{key}.preload_n", f"at least {least_n:.2f} N (the "
                f"{moving_kg:.3g} kg cup and carriage's weight plus Franka's 13 m/s^2, so "
                "that they stay at the stop while the arm moves)", self.preload_n)


@dataclass
class RobotConfig:
    """Where the basket waits, and how it faces the throw."""

    # Basket centre at home, on the interception plane (X, Y) [m].
    home_xy_m: list[float] = field(default_factory=lambda: [0.0, 0.30])
    # Basket axis tilted from vertical toward the thrower [deg]. A basket that opens
    # horizontally lets the toy fall out after the hit (feasibility trial: ~35 deg).
    basket_tilt_deg: float = 35.0
    # The home posture among those that put the basket there: centred (every joint near
    # the middle of its range) or agile (the basket moves fastest in the plane under
    # the joint limits; control/home_pose.py, control/reach.py).
    posture: str = "centred"
    basket_mount: BasketMountConfig = field(default_factory=BasketMountConfig)


    def validate(self, where: str, key: str = "robot") -> None:
        """Home [X, Y], a known posture, a usable mount, a tilt of 0-80 degrees."""
        require(len(self.home_xy_m) == 2, where, f"{key}.home_xy_m", "two numbers [X, Y]",
                self.home_xy_m)
        require_choice(self.posture, POSTURES, where, f"{key}.posture")
        self.basket_mount.validate(where, f"{key}.basket_mount")
        require(0.0 <= self.basket_tilt_deg <= 80.0, where, f"{key}.basket_tilt_deg",
                "0 to 80 degrees from vertical", self.basket_tilt_deg)
