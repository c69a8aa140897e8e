"""CatchJudge: decides from the simulated physics whether a throw was caught.

Caught: Piglet's centre of mass lies inside the basket and moves less than
`rest_speed_m_s` relative to it, without a break, for `rest_duration_s`. Missed: it
comes near the floor, or it was in the basket and then left it, or nothing was decided
before `timeout_s`.

The plane crossing ends the free flight. A toy caught at the basket's lip can stop
before its centre reaches Z = -0.4 m, so when Piglet's first contact comes before the
crossing, the crossing is that of its free flight continued from the last state before
the contact (same drag law). Time of flight and miss distance are taken there.
Along the way the judge also records when the basket reached its goal, the peak
joint speeds relative to Franka's limits, and the external joint torques and
end-effector wrench during contact against Franka's collision thresholds
(drake_catch.robot_safety). With `judge.robot_safety` on, the first violation ends the
throw as `reflex`: a real Panda would have stopped there.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, replace

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import DiagramBuilder, EventStatus, LeafSystem, OutputPort

from drake_catch.contracts import InterceptEstimate, intercept_model_value
from drake_catch.frames import (
    INTERCEPTION_PLANE_Z_M,
    world_to_paper_point,
    world_to_paper_vector,
)
from drake_catch.robot_safety import (
    EndEffectorWrenchEstimator,
    Violation,
    exceeds_lower,
    first_violation,
)
from drake_catch.scenario import JudgeConfig
from drake_catch.world.aerodynamics import propagate_to_plane
from drake_catch.world.cell_world import CellWorld
from drake_catch.world.models import BASKET_CENTER_FRAME

# Basket interior (models/basket.sdf, from drake_catch/world/model_files.py) [m].
BASKET_INNER_RADIUS_M = 0.075
BASKET_DEPTH_M = 0.10
# The centre of mass may sit this far out of the opening while Piglet's body is in.
_OPENING_MARGIN_M = 0.04
# Having been in the basket, this far from its centre counts as "left" [m].
_LEFT_BASKET_DISTANCE_M = 0.25


@dataclass(frozen=True)
class JudgeState:
    """Everything the judge has seen so far (lives in the context)."""

    previous_time_s: float = -1.0
    previous_piglet_P: tuple[float, float, float] | None = None
    previous_piglet_velocity_P: tuple[float, float, float] | None = None
    previous_basket_P: tuple[float, float, float] | None = None
    first_contact_time_s: float | None = None
    crossing_time_s: float | None = None
    crossing_piglet_xy_m: tuple[float, float] | None = None
    crossing_basket_xy_m: tuple[float, float] | None = None
    # The sample nearest the plane, for throws that never cross it.
    nearest_plane_gap_m: float = math.inf
    nearest_piglet_xy_m: tuple[float, float] | None = None
    nearest_basket_xy_m: tuple[float, float] | None = None
    entered_basket: bool = False
    at_rest_since_s: float | None = None
    goal_reached_time_s: float | None = None
    peak_joint_speed_ratio: tuple[float, ...] = field(default_factory=lambda: (0.0,) * 7)
    peak_joint_speed_ratio_in_flight: tuple[float, ...] = field(
        default_factory=lambda: (0.0,) * 7)
    # max |tau_ext_i| [N m] and max |wrench component| (Franka's order) over the throw.
    peak_external_torque_nm: tuple[float, ...] = field(default_factory=lambda: (0.0,) * 7)
    peak_external_wrench: tuple[float, ...] = field(default_factory=lambda: (0.0,) * 6)
    violation: Violation | None = None
    violation_time_s: float | None = None
    contact_flagged: bool = False
    outcome: str | None = None
    decided_time_s: float | None = None

    def __deepcopy__(self, memo) -> JudgeState:
        # Frozen and made of immutable values: Drake's state copies can share it.
        return self


@dataclass(frozen=True)
class ThrowOutcome:
    """The record of one judged throw; positions in the paper frame."""

    caught: bool
    outcome: str  # caught, reflex, floor, left_basket or timeout
    miss_distance_m: float
    time_of_flight_s: float | None
    crossed_plane: bool
    crossing_xy_m: tuple[float, float] | None
    basket_xy_at_crossing_m: tuple[float, float] | None
    time_to_goal_s: float | None
    first_contact_time_s: float | None
    decided_time_s: float | None
    # max |v_i| / v_max_i over the whole throw, and before Piglet's first contact.
    peak_joint_speed_ratio: tuple[float, ...]
    peak_joint_speed_ratio_in_flight: tuple[float, ...]
    # Franka's safety layer (recorded whether judge.robot_safety is on or off).
    peak_external_torque_nm: tuple[float, ...]
    peak_external_wrench: tuple[float, ...]  # |Fx| |Fy| |Fz| [N], |Mx| |My| |Mz| [N m]
    safety_violation: str | None  # the first upper limit exceeded, in words
    safety_violation_kind: str | None  # joint_speed, joint_torque or cartesian_force
    safety_violation_time_s: float | None
    contact_flagged: bool  # a lower collision threshold was exceeded

    def as_dict(self) -> dict:
        return asdict(self)


def in_basket(p_C: np.ndarray) -> bool:
    """Whether a point given in the basket-centre frame C (z out of the opening) is inside."""
    radial = math.hypot(p_C[0], p_C[1])
    return radial <= BASKET_INNER_RADIUS_M and -BASKET_DEPTH_M <= p_C[2] <= _OPENING_MARGIN_M


class CatchJudge(LeafSystem):
    """Plant poses, velocities and Panda state in; the verdict lives in its state."""

    def __init__(self, config: JudgeConfig, piglet_body_index, basket_body_index,
                 X_BC: RigidTransform, joint_velocity_limits: np.ndarray, period_s: float,
                 drag_constant_per_m: float, wrench_estimator: EndEffectorWrenchEstimator):
        super().__init__()
        self._config = config
        self._k = drag_constant_per_m
        self._piglet = int(piglet_body_index)
        self._basket = int(basket_body_index)
        self._X_BC = X_BC
        self._v_max = np.asarray(joint_velocity_limits, dtype=float)
        self._wrench = wrench_estimator
        self._poses = self.DeclareAbstractInputPort(
            "body_poses", AbstractValue.Make([RigidTransform()]))
        self._velocities = self.DeclareAbstractInputPort(
            "body_spatial_velocities", AbstractValue.Make([SpatialVelocity()]))
        self._panda_state = self.DeclareVectorInputPort("panda_state", 2 * len(self._v_max))
        self._intercept = self.DeclareAbstractInputPort("intercept", intercept_model_value())
        # 1.0 while Piglet touches anything (world.contact.ContactSensor).
        self._contact = self.DeclareVectorInputPort("piglet_contact", 1)
        # The contact forces' generalized forces on the arm's joints [N m].
        self._external_torque = self.DeclareVectorInputPort("panda_external_torque",
                                                            len(self._v_max))
        self._state = self.DeclareAbstractState(AbstractValue.Make(JudgeState()))
        self.DeclarePeriodicUnrestrictedUpdateEvent(period_s, 0.0, self._update)

    # --- reading the verdict -------------------------------------------------------
    def judge_state(self, context) -> JudgeState:
        return context.get_abstract_state(self._state).get_value()

    def decided(self, context) -> bool:
        return self.judge_state(context).outcome is not None

    def monitor(self, root_context) -> EventStatus:
        """For Simulator.set_monitor: stops the simulation once the throw is decided."""
        if self.decided(self.GetMyContextFromRoot(root_context)):
            return EventStatus.ReachedTermination(self, "throw decided")
        return EventStatus.Succeeded()

    def external_torque(self, context) -> np.ndarray:
        """The external joint torques now [N m]: zero unless Piglet touches something."""
        if self._contact.Eval(context)[0] <= 0.5:
            return np.zeros(len(self._v_max))
        return np.array(self._external_torque.Eval(context))

    def external_wrench(self, context) -> np.ndarray:
        """Franka's estimate of the wrench at the basket centre now (base frame)."""
        q = self._panda_state.Eval(context)[:len(self._v_max)]
        return self._wrench_of(q, self.external_torque(context))

    def _wrench_of(self, q: np.ndarray, external_torque_nm: np.ndarray) -> np.ndarray:
        """pinv(J^T) tau, skipping the Jacobian when nothing external acts."""
        if not external_torque_nm.any():
            return np.zeros(6)
        return self._wrench.wrench(q, external_torque_nm)

    def outcome(self, context) -> ThrowOutcome:
        s = self.judge_state(context)
        crossed = s.crossing_time_s is not None
        piglet_xy = s.crossing_piglet_xy_m if crossed else s.nearest_piglet_xy_m
        basket_xy = s.crossing_basket_xy_m if crossed else s.nearest_basket_xy_m
        miss = (math.dist(piglet_xy, basket_xy) if piglet_xy is not None and basket_xy
                is not None else math.inf)
        outcome = s.outcome or "timeout"
        return ThrowOutcome(
            caught=outcome == "caught",
            outcome=outcome,
            miss_distance_m=miss,
            time_of_flight_s=s.crossing_time_s,
            crossed_plane=crossed,
            crossing_xy_m=piglet_xy,
            basket_xy_at_crossing_m=basket_xy,
            time_to_goal_s=s.goal_reached_time_s,
            first_contact_time_s=s.first_contact_time_s,
            decided_time_s=s.decided_time_s,
            peak_joint_speed_ratio=s.peak_joint_speed_ratio,
            peak_joint_speed_ratio_in_flight=s.peak_joint_speed_ratio_in_flight,
            peak_external_torque_nm=s.peak_external_torque_nm,
            peak_external_wrench=s.peak_external_wrench,
            safety_violation=None if s.violation is None else s.violation.describe(),
            safety_violation_kind=None if s.violation is None else s.violation.kind,
            safety_violation_time_s=s.violation_time_s,
            contact_flagged=s.contact_flagged,
        )

    # --- the update ---------------------------------------------------------------
    def _update(self, context, state) -> None:
        s = context.get_abstract_state(self._state).get_value()
        if s.outcome is not None:
            return
        t = context.get_time()
        poses = self._poses.Eval(context)
        velocities = self._velocities.Eval(context)
        X_WP = poses[self._piglet]
        X_WC = poses[self._basket] @ self._X_BC
        piglet_P = world_to_paper_point(X_WP.translation())
        basket_P = world_to_paper_point(X_WC.translation())
        piglet_v_P = world_to_paper_vector(velocities[self._piglet].translational())
        changes: dict = {}
        touching = (s.first_contact_time_s is None
                    and self._contact.Eval(context)[0] > 0.5)
        if touching:
            changes["first_contact_time_s"] = t

        # Plane crossing, interpolated between samples.
        gap = abs(piglet_P[2] - INTERCEPTION_PLANE_Z_M)
        if gap < s.nearest_plane_gap_m and s.crossing_time_s is None:
            changes.update(nearest_plane_gap_m=gap,
                           nearest_piglet_xy_m=(float(piglet_P[0]), float(piglet_P[1])),
                           nearest_basket_xy_m=(float(basket_P[0]), float(basket_P[1])))
        if (s.crossing_time_s is None and s.previous_piglet_P is not None
                and s.previous_piglet_P[2] > INTERCEPTION_PLANE_Z_M >= piglet_P[2]):
            z0, z1 = s.previous_piglet_P[2], piglet_P[2]
            w = (z0 - INTERCEPTION_PLANE_Z_M) / (z0 - z1)
            p = (1 - w) * np.asarray(s.previous_piglet_P) + w * piglet_P
            b = (1 - w) * np.asarray(s.previous_basket_P) + w * basket_P
            changes.update(crossing_time_s=(1 - w) * s.previous_time_s + w * t,
                           crossing_piglet_xy_m=(float(p[0]), float(p[1])),
                           crossing_basket_xy_m=(float(b[0]), float(b[1])))
        elif (touching and s.crossing_time_s is None and s.previous_piglet_P is not None
              and s.previous_piglet_P[2] > INTERCEPTION_PLANE_Z_M):
            # Stopped before the plane: continue the free flight from the last state.
            crossing = propagate_to_plane(np.asarray(s.previous_piglet_P),
                                          np.asarray(s.previous_piglet_velocity_P),
                                          self._k, INTERCEPTION_PLANE_Z_M, max_time_s=0.5)
            if crossing is not None:
                changes.update(
                    crossing_time_s=s.previous_time_s + crossing.time_to_cross_s,
                    crossing_piglet_xy_m=(float(crossing.position_m[0]),
                                          float(crossing.position_m[1])),
                    crossing_basket_xy_m=(float(basket_P[0]), float(basket_P[1])))

        # When the basket first reached the published goal.
        estimate = self._intercept.Eval(context)
        if s.goal_reached_time_s is None and isinstance(estimate, InterceptEstimate):
            if math.dist(estimate.point_m, basket_P[:2]) <= self._config.goal_tolerance_m:
                changes["goal_reached_time_s"] = t

        # Peak joint speeds relative to Franka's limits.
        panda_state = self._panda_state.Eval(context)
        q, v = panda_state[:len(self._v_max)], panda_state[len(self._v_max):]
        ratio = np.abs(v) / self._v_max
        changes["peak_joint_speed_ratio"] = tuple(
            np.maximum(s.peak_joint_speed_ratio, ratio).tolist())
        if s.first_contact_time_s is None and not touching:
            changes["peak_joint_speed_ratio_in_flight"] = tuple(
                np.maximum(s.peak_joint_speed_ratio_in_flight, ratio).tolist())

        # What Franka's safety layer sees: external torques and wrench while in contact.
        tau_ext = self.external_torque(context)
        wrench = self._wrench_of(q, tau_ext)
        changes["peak_external_torque_nm"] = tuple(
            np.maximum(s.peak_external_torque_nm, np.abs(tau_ext)).tolist())
        changes["peak_external_wrench"] = tuple(
            np.maximum(s.peak_external_wrench, np.abs(wrench)).tolist())
        thresholds = self._config.collision_behavior
        changes["contact_flagged"] = s.contact_flagged or exceeds_lower(tau_ext, wrench,
                                                                       thresholds)
        violation = s.violation
        if violation is None:
            violation = first_violation(v, self._v_max, tau_ext, wrench, thresholds)
            if violation is not None:
                changes.update(violation=violation, violation_time_s=t)

        # Caught or missed.
        p_C = X_WC.inverse() @ X_WP.translation()
        inside = in_basket(p_C)
        V_WBasket = velocities[self._basket]
        p_BasketPiglet_W = X_WP.translation() - poses[self._basket].translation()
        w = V_WBasket.rotational()
        v_basket_at_piglet = V_WBasket.translational() + np.array([  # v + w x r
            w[1] * p_BasketPiglet_W[2] - w[2] * p_BasketPiglet_W[1],
            w[2] * p_BasketPiglet_W[0] - w[0] * p_BasketPiglet_W[2],
            w[0] * p_BasketPiglet_W[1] - w[1] * p_BasketPiglet_W[0]])
        relative_speed = float(np.linalg.norm(
            velocities[self._piglet].translational() - v_basket_at_piglet))
        resting = inside and relative_speed <= self._config.rest_speed_m_s
        rest_since = None
        if resting:
            rest_since = s.at_rest_since_s if s.at_rest_since_s is not None else t
        changes.update(at_rest_since_s=rest_since, entered_basket=s.entered_basket or inside)
        outcome = None
        if self._config.robot_safety and violation is not None:
            outcome = "reflex"
        elif rest_since is not None and t - rest_since >= self._config.rest_duration_s:
            outcome = "caught"
        elif X_WP.translation()[2] <= self._config.floor_height_m:
            outcome = "floor"
        elif s.entered_basket and np.linalg.norm(p_C) > _LEFT_BASKET_DISTANCE_M:
            outcome = "left_basket"
        elif t >= self._config.timeout_s:
            outcome = "timeout"
        if outcome is not None:
            changes.update(outcome=outcome, decided_time_s=t)

        changes.update(previous_time_s=t, previous_piglet_P=tuple(piglet_P.tolist()),
                       previous_piglet_velocity_P=tuple(piglet_v_P.tolist()),
                       previous_basket_P=tuple(basket_P.tolist()))
        state.get_mutable_abstract_state(self._state).set_value(replace(s, **changes))


def add_judge(builder: DiagramBuilder, world: CellWorld, robot_plant: MultibodyPlant,
              goal_port: OutputPort, judge: JudgeConfig, time_step_s: float) -> CatchJudge:
    """The cell's judge step: the judge reads the plant, the arm, the goal and contacts.

    `robot_plant` is the controller's model of the arm: its joint velocity limits, and
    Franka's estimate of the end-effector wrench from the external joint torques.
    """
    catch_judge = builder.AddNamedSystem("catch_judge", CatchJudge(
        judge, world.thrown.index(), world.basket.index(), world.X_BC,
        robot_plant.GetVelocityUpperLimits(), time_step_s, world.nominal_drag_per_m,
        EndEffectorWrenchEstimator(robot_plant, BASKET_CENTER_FRAME)))
    world.connect_kinematics(builder, catch_judge)
    panda = world.instances.robot.panda
    builder.Connect(world.plant.get_state_output_port(panda),
                    catch_judge.GetInputPort("panda_state"))
    builder.Connect(goal_port, catch_judge.GetInputPort("intercept"))
    builder.Connect(world.thrown_contact, catch_judge.GetInputPort("piglet_contact"))
    builder.Connect(world.panda_external_torque,
                    catch_judge.GetInputPort("panda_external_torque"))
    return catch_judge
