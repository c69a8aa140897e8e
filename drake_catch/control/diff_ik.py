"""DifferentialIkCommander: Drake's differential IK from basket velocity to joint commands.

Each period, DoDifferentialInverseKinematics finds the joint velocities that best give
the commanded basket velocity within the Panda's joint position, velocity and
acceleration limits, pulled toward the home posture in the null space (with
`free_basket_spin`, the spin about the round basket's own axis is left free too). Its
solution satisfies J v = alpha V with 0 <= alpha <= 1, so the basket never moves faster
than the command, which VelocityController keeps within Franka's 1.7 m/s. The commanded
joint positions are integrated from them (as DifferentialInverseKinematicsIntegrator
does), and [q; v] is the desired state of the joint controller; the step's joint
acceleration is a second output, for a controller that feeds it forward.
"""

from __future__ import annotations

import numpy as np
from pydrake.multibody.inverse_kinematics import (
    DifferentialInverseKinematicsParameters,
    DifferentialInverseKinematicsStatus,
    DoDifferentialInverseKinematics,
)
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.framework import LeafSystem

from drake_catch.franka_limits import JOINT_ACCELERATION_LIMITS_RAD_S2
from drake_catch.scenario import DiffIkConfig

# Bisections toward an infeasible command, over log2 of the fraction of the way from
# -14 to 0: the fraction found is within a factor 2^(14/64) = 1.16 of the largest.
_BLEND_BISECTIONS = 6
_BLEND_MIN_LOG2 = -14.0
# Franka's joint acceleration limits [rad/s^2] (drake_catch.franka_limits).
PANDA_ACCELERATION_LIMITS_RAD_S2 = JOINT_ACCELERATION_LIMITS_RAD_S2


def make_diff_ik_parameters(plant: MultibodyPlant, config: DiffIkConfig, q_home: np.ndarray,
                            period_s: float) -> DifferentialInverseKinematicsParameters:
    """Drake's diff-IK parameters with the Panda's published limits."""
    n = plant.num_positions()
    params = DifferentialInverseKinematicsParameters(n, plant.num_velocities())
    params.set_time_step(period_s)
    margin = config.position_margin_rad
    params.set_joint_position_limits((plant.GetPositionLowerLimits() + margin,
                                      plant.GetPositionUpperLimits() - margin))
    fraction = config.velocity_limit_fraction
    params.set_joint_velocity_limits((fraction * plant.GetVelocityLowerLimits(),
                                      fraction * plant.GetVelocityUpperLimits()))
    params.set_joint_acceleration_limits((-PANDA_ACCELERATION_LIMITS_RAD_S2,
                                          PANDA_ACCELERATION_LIMITS_RAD_S2))
    params.set_nominal_joint_position(np.asarray(q_home))
    params.set_joint_centering_gain(config.joint_centering_gain_per_s * np.eye(n))
    if config.free_basket_spin:
        # Commands are given in the basket frame C, whose z is the basket's axis.
        params.set_end_effector_velocity_flag([True, True, False, True, True, True])
    return params


class DifferentialIkCommander(LeafSystem):
    """V_WC_desired (6) in; desired joint state [q; v] (14) out, at a fixed rate."""

    def __init__(self, robot_plant: MultibodyPlant, frame_name: str, config: DiffIkConfig,
                 q_home: np.ndarray, rate_hz: float):
        super().__init__()
        self._plant = robot_plant
        self._frame = robot_plant.GetFrameByName(frame_name)
        # Scratch context for Jacobians only; the commanded state lives in this
        # system's discrete state.
        self._scratch = robot_plant.CreateDefaultContext()
        self._period_s = 1.0 / rate_hz
        self._params = make_diff_ik_parameters(robot_plant, config, q_home, self._period_s)
        self._n = robot_plant.num_positions()
        self._velocity_limits = self._params.get_joint_velocity_limits()
        self._free_spin = config.free_basket_spin
        self._blend = config.follow_nearest_feasible
        self._V = self.DeclareVectorInputPort("V_WC_desired", 6)
        self._state = self.DeclareDiscreteState(
            np.concatenate([np.asarray(q_home, dtype=float), np.zeros(self._n)]))
        # The commanded joint acceleration of the last step, for a controller that
        # feeds it forward.
        self._acceleration = self.DeclareDiscreteState(self._n)
        self.DeclarePeriodicDiscreteUpdateEvent(self._period_s, 0.0, self._update)
        self.DeclareStateOutputPort("desired_state", self._state)
        self.DeclareStateOutputPort("desired_acceleration", self._acceleration)

    def _update(self, context, discrete_state) -> None:
        x = context.get_discrete_state(self._state).get_value()
        q, v = x[: self._n], x[self._n:]
        self._plant.SetPositions(self._scratch, q)
        J = self._plant.CalcJacobianSpatialVelocity(
            self._scratch, JacobianWrtVariable.kV, self._frame, [0.0, 0.0, 0.0],
            self._plant.world_frame(), self._plant.world_frame())
        V = self._V.Eval(context)
        if self._free_spin:
            # In the basket frame, so the flag can leave the spin about its axis free.
            R_CW = self._frame.CalcPoseInWorld(self._scratch).rotation().inverse().matrix()
            J = np.vstack([R_CW @ J[:3], R_CW @ J[3:]])
            V = np.concatenate([R_CW @ V[:3], R_CW @ V[3:]])
        v_next = self._solve(q, v, V, J)
        if v_next is not None:
            # kStuck only means the command was scaled down a lot (for example, a new
            # direction from rest under the acceleration limits): the velocities are
            # still feasible, and following them gets the arm moving. The QP's solver
            # tolerances, and its stuck answers, can overstep the Panda's limits
            # slightly: hold them exactly.
            step = PANDA_ACCELERATION_LIMITS_RAD_S2 * self._period_s
            v_next = np.clip(np.clip(v_next, v - step, v + step), *self._velocity_limits)
        else:
            # Infeasible: stop, as fast as the acceleration limits allow.
            limit = PANDA_ACCELERATION_LIMITS_RAD_S2 * self._period_s
            v_next = v - np.clip(v, -limit, limit)
        discrete_state.set_value(self._state,
                                 np.concatenate([q + self._period_s * v_next, v_next]))
        discrete_state.set_value(self._acceleration, (v_next - v) / self._period_s)

    def _solve(self, q: np.ndarray, v: np.ndarray, V: np.ndarray,
               J: np.ndarray) -> np.ndarray | None:
        """Joint velocities for the command V, or for the nearest one the joints can give.

        The QP holds the command's direction exactly, so a command that turns or slows
        faster than the joints' acceleration limits allow has no solution. Then the arm
        follows the command furthest along the way from its current twist J v (which
        it can always keep for one more step) to V that has one (bisection), instead of
        braking every joint. None if not even that is feasible (a position limit).
        """
        found = self._velocities_for(q, v, V, J)
        if found is not None or not self._blend:
            return found
        current = J @ v
        # The fraction of the way is searched on a log scale, 2^-14 to 1: one step
        # from 1 m/s may only allow a few thousandths of the way to a reversal.
        low, high = _BLEND_MIN_LOG2, 0.0
        for _ in range(_BLEND_BISECTIONS):
            middle = 0.5 * (low + high)
            attempt = self._velocities_for(q, v, current + 2.0 ** middle * (V - current), J)
            if attempt is not None:
                low, found = middle, attempt
            else:
                high = middle
        return found if found is not None else self._velocities_for(q, v, current, J)

    def _velocities_for(self, q, v, V, J) -> np.ndarray | None:
        """Drake's differential IK for command V, or None when it finds no solution."""
        result = DoDifferentialInverseKinematics(q, v, V, J, self._params)
        if result.status == DifferentialInverseKinematicsStatus.kNoSolutionFound:
            return None
        return np.asarray(result.joint_velocities).reshape(-1)
