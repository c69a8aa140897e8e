"""The arm's control (`controller`, `diff_ik`, `joint_control`)."""

# No `from __future__ import annotations`: yaml_load_typed reads the field types.
import math
from dataclasses import dataclass, field

from drake_catch.scenario.errors import require, require_choice, require_positive
from drake_catch.scenario.robot import FRANKA_MAX_ACCELERATION_M_S2

CONTROLLER_APPROACHES = ("proportional", "braking")
# The longest cushioning travel [m]: from home along the mean incoming direction
# (paper (0, -0.70, -0.71)), IK with the home orientation and 0.05 rad from the joint
# limits reaches the pre-position (half the travel back toward the thrower) up to
# 0.30 m and fails at 0.35 m; forward it reaches 0.6 m.
MAX_CUSHION_DISTANCE_M = 0.6


@dataclass
class CushionConfig:
    """The cushioning catch (ours): the basket gives way along Piglet's incoming velocity.

    Before the predicted arrival the basket backs up toward the thrower, then speeds up
    along Piglet's velocity so that it moves at min(sqrt(distance_m * acceleration_m_s2),
    Franka's 1.7 m/s) at the arrival, and brakes to rest after it: the relative speed at
    contact drops by that speed. Half of distance_m is travelled before the arrival and
    half after, both at acceleration_m_s2.
    """

    enabled: bool = False
    # The whole travel along the incoming direction [m].
    distance_m: float = 0.20
    # 5.3 m/s^2: what the Panda's joints give along X at home (benchmarks/arm_reach.py),
    # under Franka's Cartesian 13 m/s^2.
    acceleration_m_s2: float = 5.3



@dataclass
class ControllerConfig:
    """The paper's per-axis velocity controller, with Franka's Cartesian limits."""

    # The paper's controller period (1000 Hz) [Hz].
    rate_hz: float = 1000.0
    # How the distance to the goal becomes a speed. proportional: the paper's, per axis,
    # gain_per_s times the distance. braking (ours): along the straight line to the
    # goal, the fastest speed that can still stop there at braking_deceleration_m_s2,
    # and braking_gain_per_s times the distance in the last centimetres.
    approach: str = "proportional"
    # Per-axis proportional gain from distance to velocity [1/s]. 7.6/s is where a
    # 1.7 m/s command can still stop at 13 m/s^2; 8/s keeps the approach brisk.
    gain_per_s: float = 8.0
    # The braking approach: a deceleration kept under Franka's 13 m/s^2, so that the
    # rate limit never cuts a stop short, and the final linear zone's gain, well under
    # the joint controller's 30 rad/s bandwidth [m/s^2, 1/s].
    braking_deceleration_m_s2: float = 10.0
    braking_gain_per_s: float = 15.0
    # Franka Cartesian limits: 1.7 m/s, 13 m/s^2, 2.5 rad/s.
    max_speed_m_s: float = 1.7
    max_acceleration_m_s2: float = FRANKA_MAX_ACCELERATION_M_S2
    max_angular_speed_rad_s: float = 2.5
    # Holds the basket's home orientation [1/s].
    orientation_gain_per_s: float = 5.0
    # Goals are clamped to this window around home, half-widths in X and Y [m]: the
    # reach the paper's arm uses (about 60 cm of travel in a 6.70 m throw), well inside
    # the Panda's workspace, so a wild estimate cannot drive the arm into its limits.
    workspace_half_extent_m: list[float] = field(default_factory=lambda: [0.35, 0.30])
    cushion: CushionConfig = field(default_factory=CushionConfig)

    def validate(self, where: str, key: str = "controller") -> None:
        """Positive rates and gains within Franka's Cartesian limits; the cushion's reach."""
        require_positive({f"{key}.{name}": getattr(self, name) for name in (
            "rate_hz", "gain_per_s", "braking_deceleration_m_s2", "braking_gain_per_s",
            "max_speed_m_s", "max_acceleration_m_s2", "max_angular_speed_rad_s")}, where)
        require_choice(self.approach, CONTROLLER_APPROACHES, where, f"{key}.approach")
        require(self.braking_deceleration_m_s2 <= self.max_acceleration_m_s2,
                where, f"{key}.braking_deceleration_m_s2",
                f"at most {key}.max_acceleration_m_s2 ({self.max_acceleration_m_s2})",
                self.braking_deceleration_m_s2)
        cushion = self.cushion
        require(math.isfinite(cushion.distance_m) and 0 < cushion.distance_m
                <= MAX_CUSHION_DISTANCE_M, where, f"{key}.cushion.distance_m",
                f"a travel in (0, {MAX_CUSHION_DISTANCE_M}] m (the arm reaches half of it "
                "back toward the thrower from home)", cushion.distance_m)
        require(math.isfinite(cushion.acceleration_m_s2) and 0 < cushion.acceleration_m_s2
                <= self.max_acceleration_m_s2, where,
                f"{key}.cushion.acceleration_m_s2",
                f"a positive number at most {key}.max_acceleration_m_s2 "
                f"({self.max_acceleration_m_s2})", cushion.acceleration_m_s2)
        require(self.max_speed_m_s <= 1.7, where, f"{key}.max_speed_m_s",
                "at most Franka's Cartesian limit of 1.7 m/s", self.max_speed_m_s)
        require(len(self.workspace_half_extent_m) == 2
                and min(self.workspace_half_extent_m) > 0, where,
                f"{key}.workspace_half_extent_m", "two positive numbers [X, Y]",
                self.workspace_half_extent_m)


@dataclass
class DiffIkConfig:
    """Drake's differential inverse kinematics, within the Panda's joint limits."""

    # Pull toward the home posture in the null space [1/s].
    joint_centering_gain_per_s: float = 1.0
    # Keep this far inside the published joint position limits [rad].
    position_margin_rad: float = 0.05
    # Command at most this fraction of the published joint velocity limits, so that
    # the joint controller's tracking overshoot stays within them.
    velocity_limit_fraction: float = 0.9
    # The basket is round, so its spin about its own axis changes nothing for a catch.
    # Left free, that freedom lets the joints move the basket faster under their
    # limits: at home, 13.8 against 5.3 m/s^2 and 2.1 against 0.77 m/s along X
    # (docs/sources.md, "The arm's reach in the plane").
    free_basket_spin: bool = False
    # A command that turns or slows faster than the joints allow has no exact solution:
    # follow the nearest one on the way from the current twist (true), or brake every
    # joint until the command is feasible again (false), which stalls the basket in most
    # approaches. Held-out, colour + EKF (examples/results/*_0.5): true catches 316
    # against 304 of 400 at the paper's latency (p = 0.22) but 303 against 324 with our
    # measured latency (p = 0.008, 83 against 60 bounces out of the basket): off.
    follow_nearest_feasible: bool = False

    def validate(self, where: str, key: str = "diff_ik") -> None:
        """A velocity limit fraction in (0, 1]."""
        require(0 < self.velocity_limit_fraction <= 1, where,
                f"{key}.velocity_limit_fraction", "a fraction in (0, 1]",
                self.velocity_limit_fraction)


@dataclass
class JointControlConfig:
    """Inverse-dynamics joint controller that tracks the commanded joint trajectory."""

    natural_frequency_rad_s: float = 30.0
    damping_ratio: float = 1.0
    # Feed the commanded joint acceleration forward (computed torque on the full model),
    # so the arm follows the commanded trajectory without the feedback loop's lag of
    # about 2 zeta / omega = 67 ms; off, the feedback alone tracks it.
    feedforward_acceleration: bool = False

    def validate(self, where: str, key: str = "joint_control") -> None:
        """A positive natural frequency."""
        require_positive({f"{key}.natural_frequency_rad_s": self.natural_frequency_rad_s},
                         where)
