"""drake-franka-driver in velocity mode, simulated: what the station's Panda listens to.

The real driver hands each `lcmt_panda_command`'s joint velocities to libfranka's joint
velocity interface, and Franka's controller tracks them; it publishes `lcmt_panda_status`
every millisecond. Here the commanded velocity is integrated, once per control period,
into the desired joint state that the station's joint controller (the stand-in for
Franka's, `control.cell_control.add_joint_control`) tracks, exactly as the in-process
cell's differential IK integrates its own. A command that is not for velocity mode, or
not 7 joints, is not followed: the desired velocity goes to zero (the real driver stops
with an error), and the status's `control_command_success_rate` counts it.
"""

from __future__ import annotations

import numpy as np
from drake import lcmt_panda_command, lcmt_panda_status
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from drake_catch.franka_limits import CONTROL_PERIOD_S
from drake_catch.hardware.messages import to_utime

PANDA_JOINTS = 7


def command_velocity(command: lcmt_panda_command) -> np.ndarray | None:
    """The joint velocities a command asks for, or None if the driver cannot follow it."""
    if (command.control_mode_expected != lcmt_panda_status.CONTROL_MODE_VELOCITY
            or command.num_joint_velocity != PANDA_JOINTS):
        return None
    velocity = np.asarray(command.joint_velocity, dtype=float)
    return velocity if np.all(np.isfinite(velocity)) else None


class SimulatedPandaDriver(LeafSystem):
    """`panda_command` in; the desired joint state and acceleration, and `panda_status`, out.

    Inputs also read the arm's measured state [q; v], the commanded and the external
    joint torques, for the status. `panda_command` unconnected or empty holds the arm.
    """

    def __init__(self, q_home: np.ndarray, period_s: float = CONTROL_PERIOD_S):
        super().__init__()
        self._n = PANDA_JOINTS
        self._period_s = period_s
        self._command = self.DeclareAbstractInputPort(
            "panda_command", AbstractValue.Make(lcmt_panda_command()))
        self._state_in = self.DeclareVectorInputPort("panda_state", 2 * self._n)
        self._torque = self.DeclareVectorInputPort("torque_commanded", self._n)
        self._external = self.DeclareVectorInputPort("torque_external", self._n)
        self._desired = self.DeclareDiscreteState(
            np.concatenate([np.asarray(q_home, dtype=float), np.zeros(self._n)]))
        self._acceleration = self.DeclareDiscreteState(self._n)
        # [commands followed, commands refused], for the status's success rate.
        self._counts = self.DeclareDiscreteState(2)
        self.DeclarePeriodicDiscreteUpdateEvent(period_s, 0.0, self._update)
        self.DeclareStateOutputPort("desired_state", self._desired)
        self.DeclareStateOutputPort("desired_acceleration", self._acceleration)
        self.DeclareAbstractOutputPort(
            "panda_status", lambda: AbstractValue.Make(lcmt_panda_status()), self._status)

    def _update(self, context, discrete_state) -> None:
        x = context.get_discrete_state(self._desired).get_value()
        q, v = x[: self._n], x[self._n:]
        command = (self._command.Eval(context) if self._command.HasValue(context)
                   else lcmt_panda_command())
        velocity = command_velocity(command)
        counts = context.get_discrete_state(self._counts).get_value().copy()
        if velocity is None:
            velocity = np.zeros(self._n)
            # An empty command (none received yet) is a hold, not a refusal.
            counts[1] += command.num_joint_velocity > 0 or command.utime > 0
        else:
            counts[0] += 1
        discrete_state.set_value(self._desired,
                                 np.concatenate([q + self._period_s * velocity, velocity]))
        discrete_state.set_value(self._acceleration, (velocity - v) / self._period_s)
        discrete_state.set_value(self._counts, counts)

    def _status(self, context, output) -> None:
        now_utime = to_utime(context.get_time())
        measured = self._state_in.Eval(context)
        desired = context.get_discrete_state(self._desired).get_value()
        torque = list(map(float, self._torque.Eval(context)))
        followed, refused = context.get_discrete_state(self._counts).get_value()
        status = lcmt_panda_status()
        status.utime = status.robot_utime = now_utime
        status.num_joints = self._n
        status.joint_position = list(map(float, measured[: self._n]))
        status.joint_velocity = list(map(float, measured[self._n:]))
        status.joint_position_desired = list(map(float, desired[: self._n]))
        status.joint_velocity_desired = list(map(float, desired[self._n:]))
        status.joint_acceleration_desired = list(map(
            float, context.get_discrete_state(self._acceleration).get_value()))
        # Franka reports the link-side torque it measures; the simulated joints have no
        # torque sensors, so the commanded (limited) torque stands in for it.
        status.joint_torque = torque
        status.joint_torque_desired = torque
        status.joint_torque_external = list(map(float, self._external.Eval(context)))
        status.control_command_success_rate = (
            1.0 if followed + refused == 0 else float(followed / (followed + refused)))
        status.robot_mode = lcmt_panda_status.kMove
        status.control_mode = lcmt_panda_status.CONTROL_MODE_VELOCITY
        output.set_value(status)


