"""The judge's section (`judge`): when a throw is caught, and Franka's safety layer."""

# No `from __future__ import annotations`: yaml_load_typed reads the field types.
import math
from dataclasses import dataclass, field

from drake_catch.scenario.errors import require, require_positive


@dataclass
class CollisionBehaviorConfig:
    """Franka's collision thresholds, as libfranka's `setCollisionBehavior` takes them.

    The four-array form (the same values while accelerating and at nominal speed).
    Defaults: what Franka's ROS 2 driver sets (docs/sources.md). Above a lower
    threshold the robot flags a contact; above an upper one it stops with a reflex.
    """

    # External joint torques [N m], joints 1-7.
    lower_torque_thresholds: list[float] = field(
        default_factory=lambda: [25.0, 25.0, 22.0, 20.0, 19.0, 17.0, 14.0])
    upper_torque_thresholds: list[float] = field(
        default_factory=lambda: [35.0, 35.0, 32.0, 30.0, 29.0, 27.0, 24.0])
    # External wrench at the end effector (the basket centre), in the base frame:
    # force x, y, z [N], then moment about x, y, z [N m].
    lower_force_thresholds: list[float] = field(
        default_factory=lambda: [30.0, 30.0, 30.0, 25.0, 25.0, 25.0])
    upper_force_thresholds: list[float] = field(
        default_factory=lambda: [40.0, 40.0, 40.0, 35.0, 35.0, 35.0])

    def validate(self, where: str, key: str = "judge.collision_behavior") -> None:
        """Seven joint torques and six wrench components, finite, positive, lower <= upper."""
        for kind, count in (("torque", 7), ("force", 6)):
            lower = getattr(self, f"lower_{kind}_thresholds")
            upper = getattr(self, f"upper_{kind}_thresholds")
            for bound, values in (("lower", lower), ("upper", upper)):
                require(len(values) == count
                        and all(math.isfinite(v) and v > 0 for v in values),
                        where, f"{key}.{bound}_{kind}_thresholds",
                        f"{count} finite positive numbers", values)
            require(all(lo <= up for lo, up in zip(lower, upper)), where,
                    f"{key}.upper_{kind}_thresholds",
                    f"each at least its lower_{kind}_thresholds value {lower}", upper)


@dataclass
class JudgeConfig:
    """When a throw counts as caught or missed."""

    # What a real Panda's safety layer watches: joint speeds against Franka's limits
    # and external joint torques and end-effector wrench against the collision
    # thresholds. On: a throw that violates them ends as `reflex`, not caught.
    robot_safety: bool = True
    collision_behavior: CollisionBehaviorConfig = field(
        default_factory=CollisionBehaviorConfig)

    # Caught: at rest in the basket for this long [s].
    rest_duration_s: float = 0.3
    # "At rest": speed relative to the basket below this [m/s].
    rest_speed_m_s: float = 0.15
    # The basket "reached the goal" within this in-plane distance [m].
    goal_tolerance_m: float = 0.01
    # Missed: the centre of mass came this close to the floor [m].
    floor_height_m: float = 0.15
    # Missed if undecided this long after release [s].
    timeout_s: float = 4.0

    def validate(self, where: str, key: str = "judge") -> None:
        """Positive durations and usable collision thresholds."""
        require_positive({f"{key}.rest_duration_s": self.rest_duration_s,
                          f"{key}.timeout_s": self.timeout_s}, where)
        self.collision_behavior.validate(where, f"{key}.collision_behavior")
