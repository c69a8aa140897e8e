"""VelocityController: the paper's 1 kHz controller, from goal to Cartesian velocity.

Each period it measures the basket centre, takes the distance to the goal on the
interception plane (the latest published interception point, or home when there is
none), and turns it into a velocity command: the paper's, proportional per axis and
saturated per axis and in norm at Franka's 1.7 m/s, or (`approach: braking`) the
fastest speed that can still stop at the goal; either is rate-limited at Franka's
13 m/s^2. The depth axis is held on the plane and the basket's orientation at home.
Goals are clamped to a window around home (`workspace_half_extent_m`).

With `cushion.enabled` (ours, after CushionCatch), the goal also moves along Piglet's
predicted incoming velocity around the predicted arrival: the basket backs up toward
the thrower, meets Piglet moving with it and brakes after the contact (cushion_profile),
the profile's speed fed forward.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import LeafSystem

from drake_catch.contracts import InterceptEstimate, intercept_model_value
from drake_catch.control.reach import PlaneReach, reach_along
from drake_catch.frames import (
    INTERCEPTION_PLANE_Z_M,
    paper_to_world_vector,
    world_to_paper_point,
)
from drake_catch.scenario import ControllerConfig


def clip_norm(vector: np.ndarray, limit: float) -> np.ndarray:
    """Scales `vector` down so its norm is at most `limit`, keeping its direction."""
    norm = float(np.linalg.norm(vector))
    return vector if norm <= limit else vector * (limit / norm)


# Where the cushion gives way when the predictor gives no velocity: straight back from
# the thrower (paper -Z).
_DEFAULT_CUSHION_DIRECTION_P = np.array([0.0, 0.0, -1.0])


def cushion_speed_m_s(config: ControllerConfig) -> float:
    """The basket's speed at the arrival: sqrt(distance * acceleration), at most v_max."""
    c = config.cushion
    return min(math.sqrt(c.distance_m * c.acceleration_m_s2), config.max_speed_m_s)


def cushion_profile(time_from_arrival_s: float, config: ControllerConfig
                    ) -> tuple[float, float]:
    """Displacement [m] and speed [m/s] along the incoming direction, from the goal.

    Rest at -v^2 / 2a until v / a before the arrival, constant acceleration a up to v at
    the arrival, constant deceleration to rest at +v^2 / 2a: a bang-bang profile within
    Franka's speed and acceleration limits (validate_scenario keeps a under them).
    """
    a = config.cushion.acceleration_m_s2
    v = cushion_speed_m_s(config)
    half, ramp_s, tau = v * v / (2.0 * a), v / a, time_from_arrival_s
    if tau <= -ramp_s:
        return -half, 0.0
    if tau < 0.0:
        return -half + 0.5 * a * (tau + ramp_s) ** 2, a * (tau + ramp_s)
    if tau < ramp_s:
        return v * tau - 0.5 * a * tau * tau, v - a * tau
    return half, 0.0


def cushion_direction(estimate: InterceptEstimate) -> np.ndarray:
    """Unit vector of Piglet's predicted velocity at the crossing (paper frame)."""
    if estimate.velocity_m_s is None:
        return _DEFAULT_CUSHION_DIRECTION_P
    v = np.asarray(estimate.velocity_m_s, dtype=float)
    norm = float(np.linalg.norm(v))
    return v / norm if norm > 0 and np.all(np.isfinite(v)) else _DEFAULT_CUSHION_DIRECTION_P


def plane_velocity_command(p_P: np.ndarray, goal_xy_m: np.ndarray,
                           config: ControllerConfig,
                           goal_offset_P: np.ndarray | None = None,
                           feedforward_P: np.ndarray | None = None) -> np.ndarray:
    """The velocity command toward (goal X, goal Y, plane Z), by `config.approach` [m/s].

    proportional (the paper's): per axis, gain times distance, saturated per axis and in
    norm. braking (ours): along the line to the goal, min(v_max, sqrt(2 a d), k d), the
    fastest speed from which a deceleration a still stops at the goal (the time-optimal
    profile under a speed and an acceleration limit), linear in the last centimetres.
    A goal offset (the cushion's) moves the goal off the plane; a feedforward velocity
    is added before the speed limit.
    """
    goal = np.array([goal_xy_m[0], goal_xy_m[1], INTERCEPTION_PLANE_Z_M])
    if goal_offset_P is not None:
        goal = goal + goal_offset_P
    error = goal - p_P
    if feedforward_P is not None:
        return clip_norm(_approach_velocity(error, config) + feedforward_P,
                         config.max_speed_m_s)
    return _approach_velocity(error, config)


def _approach_velocity(error: np.ndarray, config: ControllerConfig) -> np.ndarray:
    """The velocity toward a goal `error` away, by `config.approach` [m/s]."""
    if config.approach == "braking":
        distance = float(np.linalg.norm(error))
        if distance == 0.0:
            return np.zeros(3)
        speed = min(config.max_speed_m_s,
                    np.sqrt(2.0 * config.braking_deceleration_m_s2 * distance),
                    config.braking_gain_per_s * distance)
        return error * (speed / distance)
    per_axis = np.clip(config.gain_per_s * error, -config.max_speed_m_s,
                       config.max_speed_m_s)
    return clip_norm(per_axis, config.max_speed_m_s)


class VelocityController(LeafSystem):
    """Goal and basket pose in, desired basket spatial velocity V_WC = [w; v] out."""

    def __init__(self, config: ControllerConfig, basket_body_index, X_BC: RigidTransform,
                 home_xy_m: np.ndarray, R_WC_home: RotationMatrix):
        super().__init__()
        self._config = config
        self._body = int(basket_body_index)
        self._X_BC = X_BC
        self._home_xy = np.asarray(home_xy_m, dtype=float)
        self._R_WC_home = R_WC_home
        self._period_s = 1.0 / config.rate_hz
        self._intercept = self.DeclareAbstractInputPort("intercept", intercept_model_value())
        self._poses = self.DeclareAbstractInputPort(
            "body_poses", AbstractValue.Make([RigidTransform()]))
        self._command = self.DeclareDiscreteState(6)
        self.DeclarePeriodicDiscreteUpdateEvent(self._period_s, 0.0, self._update)
        self.DeclareStateOutputPort("V_WC_desired", self._command)

    def goal_xy(self, context) -> np.ndarray:
        """The goal on the plane: the published point clamped to the window, else home."""
        estimate = self._intercept.Eval(context)
        if isinstance(estimate, InterceptEstimate):
            extent = np.asarray(self._config.workspace_half_extent_m)
            return np.clip(np.asarray(estimate.point_m, dtype=float),
                           self._home_xy - extent, self._home_xy + extent)
        return self._home_xy

    def plane_velocity(self, context, p_P: np.ndarray) -> np.ndarray:
        """The basket's velocity command in the paper frame [m/s], from the goal."""
        estimate = self._intercept.Eval(context)
        if not (self._config.cushion.enabled and isinstance(estimate, InterceptEstimate)):
            return plane_velocity_command(p_P, self.goal_xy(context), self._config)
        offset, speed = cushion_profile(context.get_time() - estimate.arrival_time_s,
                                        self._config)
        direction = cushion_direction(estimate)
        return plane_velocity_command(p_P, self.goal_xy(context), self._config,
                                      goal_offset_P=offset * direction,
                                      feedforward_P=speed * direction)

    def _update(self, context, discrete_state) -> None:
        X_WC = self._poses.Eval(context)[self._body] @ self._X_BC
        v_P = self.plane_velocity(context, world_to_paper_point(X_WC.translation()))
        rotation_error = (self._R_WC_home @ X_WC.rotation().inverse()).ToAngleAxis()
        w_W = clip_norm(self._config.orientation_gain_per_s * rotation_error.angle()
                        * rotation_error.axis(), self._config.max_angular_speed_rad_s)
        desired = np.concatenate([w_W, paper_to_world_vector(v_P)])
        previous = context.get_discrete_state(self._command).get_value()
        # Franka's Cartesian acceleration limit, on the translational part.
        step = desired - previous
        step[3:] = clip_norm(step[3:], self._config.max_acceleration_m_s2 * self._period_s)
        discrete_state.set_value(self._command, previous + step)




def time_to_reach_s(start_xy_m: np.ndarray, goal_xy_m: np.ndarray, config: ControllerConfig,
                    tolerance_m: float, step_s: float = 0.002, max_time_s: float = 2.0) -> float:
    """How long this controller takes to bring a basket at rest within tolerance of a goal.

    The same law as the controller (per-axis proportional, 1.7 m/s, 13 m/s^2), with the
    basket following its command exactly: a lower bound on the real arm's time, which a
    predictor uses to decide when the arm must start moving.
    """
    goal = np.array([goal_xy_m[0], goal_xy_m[1], INTERCEPTION_PLANE_Z_M])
    p = np.array([start_xy_m[0], start_xy_m[1], INTERCEPTION_PLANE_Z_M])
    v = np.zeros(3)
    t = 0.0
    while np.linalg.norm(goal - p) > tolerance_m and t < max_time_s:
        step = plane_velocity_command(p, goal[:2], config) - v
        v = v + clip_norm(step, config.max_acceleration_m_s2 * step_s)
        p = p + v * step_s
        t += step_s
    return t


def travel_time_model(config: ControllerConfig, reach: tuple[PlaneReach, ...] | None = None):
    """time_to_reach_s for this controller: (start_xy_m, goal_xy_m, tolerance_m) -> s.

    With a `reach` table (control.reach.reach_table from home), the speed and acceleration
    along each move's direction are capped at what the joints allow there.
    """
    def travel_time_s(start_xy_m: np.ndarray, goal_xy_m: np.ndarray, tolerance_m: float):
        limited = config
        if reach is not None:
            along = reach_along(reach, np.subtract(goal_xy_m, start_xy_m))
            limited = replace(config, max_speed_m_s=min(config.max_speed_m_s, along.speed_m_s),
                              max_acceleration_m_s2=min(config.max_acceleration_m_s2,
                                                        along.acceleration_m_s2))
        return time_to_reach_s(start_xy_m, goal_xy_m, limited, tolerance_m)
    return travel_time_s
