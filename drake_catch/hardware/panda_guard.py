"""The last system before a real Panda: it checks the robot's status and limits each command.

Between the catcher's joint velocity command and the `lcmt_panda_command` messages that
drake-franka-driver turns into libfranka calls, every millisecond:

- it refuses to command a robot whose status is not the expected one (7 joints, the
  driver in velocity mode, libfranka's robot mode kMove): nothing is sent, and the
  refusal holds until the guard is made again;
- it stops the arm when the status goes stale (`status_timeout_s` with no new
  message): the command is ramped to zero within the limits and stays there, as a lost
  driver or cable must not leave a velocity running;
- it keeps every command within Franka's joint velocity, acceleration and jerk limits
  (`limit_rate`: the ones libfranka's reflexes enforce), so the robot never stops with a
  discontinuity reflex;
- in a dry run it computes the same commands and sends none (no LCM is even given).

Its state is one `GuardState` value in the context, so a run is reproducible from it.
"""

from __future__ import annotations

import enum
import functools
import math
from dataclasses import dataclass, replace

import numpy as np
from drake import lcmt_panda_command, lcmt_panda_status
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, EventStatus, LeafSystem

from drake_catch.franka_limits import (
    CONTROL_PERIOD_S,
    JOINT_ACCELERATION_LIMITS_RAD_S2,
    JOINT_JERK_LIMITS_RAD_S3,
    JOINT_VELOCITY_LIMITS_RAD_S,
)
from drake_catch.hardware.messages import to_utime
from drake_catch.scenario import PandaGuardConfig

PANDA_JOINTS = 7
PANDA_COMMAND_CHANNEL = "PANDA_COMMAND"
PANDA_STATUS_CHANNEL = "PANDA_STATUS"
# How far under each limit libfranka's own rate limiter stays (rate_limiting.h, kLimitEps).
LIMIT_MARGIN = 1e-3


class GuardMode(enum.Enum):
    """What the guard is doing: each later mode is final."""

    WAITING = "waiting for the robot's first status"
    ACTIVE = "commanding"
    STOPPED = "stopped: ramping the command to zero"
    REFUSED = "refused: sends nothing"


@dataclass(frozen=True)
class GuardState:
    """The last command sent (velocity, acceleration) and what the guard knows of the robot."""

    mode: GuardMode = GuardMode.WAITING
    reason: str = ""
    velocity_rad_s: tuple[float, ...] = (0.0,) * PANDA_JOINTS
    acceleration_rad_s2: tuple[float, ...] = (0.0,) * PANDA_JOINTS
    # The newest status's timestamp and when (in this system's time) it arrived.
    status_utime: int = -1
    status_received_s: float = -math.inf

    def __deepcopy__(self, memo) -> GuardState:
        # Immutable: Drake's copy of the state for every 1 kHz update can share it.
        return self


@dataclass(frozen=True)
class JointLimits:
    """Per-joint limits a command keeps to [rad/s, rad/s^2, rad/s^3]."""

    velocity: np.ndarray
    acceleration: np.ndarray
    jerk: np.ndarray

    @classmethod
    @functools.lru_cache(maxsize=8)
    def franka(cls, fraction: float = 1.0) -> JointLimits:
        """Franka's limits times `fraction`, made once per fraction (read every tick)."""
        return cls(fraction * JOINT_VELOCITY_LIMITS_RAD_S,
                   fraction * JOINT_ACCELERATION_LIMITS_RAD_S2,
                   fraction * JOINT_JERK_LIMITS_RAD_S3)


def limit_rate(desired: np.ndarray, velocity: np.ndarray, acceleration: np.ndarray,
               limits: JointLimits, dt: float = CONTROL_PERIOD_S) -> tuple[np.ndarray, np.ndarray]:
    """The next command toward `desired` that keeps to the jerk, acceleration and speed limits.

    The acceleration is held where braking at the jerk limit, period by period, still
    ends at the desired velocity (clipped to the speed limit), so the command approaches
    it without overshoot; the jerk limit binds first when the desired velocity jumps.
    Returns the command's velocity and acceleration.
    """
    v_max, a_max, j_max = limits.velocity, limits.acceleration, limits.jerk
    step = j_max * dt

    def room(gap: np.ndarray) -> np.ndarray:
        # This period at a, then down by the jerk limit's step s = j dt a period, adds
        # a^2 / 2j + a dt / 2 to the velocity, and up to s dt / 8 more where a is not a
        # whole number of steps: at most the gap. A gap of one step or less is closed in
        # one period, from which the jerk limit can still return to zero.
        gap = np.maximum(gap, 0.0)
        braking = np.sqrt((step / 2) ** 2 + 2.0 * j_max * np.maximum(gap - step * dt / 8, 0.0))
        return np.minimum(a_max, np.maximum(braking - step / 2, np.minimum(gap / dt, step)))

    # The speed limit less libfranka's margin (kLimitEps).
    reach = v_max - LIMIT_MARGIN
    gap = np.clip(desired, -reach, reach) - velocity
    toward = room(np.abs(gap))
    wanted = np.clip(gap / dt, -toward, toward)
    # The speed limit holds whatever the target did; the jerk limit holds over both.
    wanted = np.clip(wanted, -room(reach + velocity), room(reach - velocity))
    new_acceleration = np.clip(wanted, np.maximum(acceleration - step, -a_max),
                               np.minimum(acceleration + step, a_max))
    return velocity + new_acceleration * dt, new_acceleration


def status_problem(status: lcmt_panda_status) -> str:
    """Why a status does not allow velocity commands, or "" when it does."""
    if status.num_joints != PANDA_JOINTS:
        return f"the status has {status.num_joints} joints, expected {PANDA_JOINTS}"
    if status.control_mode != lcmt_panda_status.CONTROL_MODE_VELOCITY:
        return (f"the driver is in control mode {status.control_mode}, expected velocity"
                f" ({lcmt_panda_status.CONTROL_MODE_VELOCITY})")
    if status.robot_mode != lcmt_panda_status.kMove:
        return (f"the robot is in mode {status.robot_mode}, expected kMove"
                f" ({lcmt_panda_status.kMove})")
    return ""


def guard_step(state: GuardState, now_s: float, status: lcmt_panda_status,
               desired: np.ndarray, config: PandaGuardConfig) -> GuardState:
    """One control period: the new state given the newest status and the desired command."""
    if state.mode is GuardMode.REFUSED:
        return state
    fresh = status.utime != state.status_utime and (status.num_joints or status.utime)
    if fresh:
        state = replace(state, status_utime=status.utime, status_received_s=now_s)
        problem = status_problem(status)
        if problem:
            return replace(state, mode=GuardMode.REFUSED, reason=problem,
                           acceleration_rad_s2=(0.0,) * PANDA_JOINTS)
        if state.mode is GuardMode.WAITING:
            # Start from where the robot's command is, at rest in acceleration.
            state = replace(state, mode=GuardMode.ACTIVE,
                            velocity_rad_s=tuple(map(float, status.joint_velocity)))
    if state.mode is GuardMode.WAITING:
        return state
    age_s = now_s - state.status_received_s
    # In whole microseconds, as the statuses are stamped: 5 ms is not yet over 5 ms.
    if state.mode is GuardMode.ACTIVE and round(age_s * 1e6) > round(
            config.status_timeout_s * 1e6):
        state = replace(state, mode=GuardMode.STOPPED,
                        reason=f"no status for {1e3 * age_s:.1f} ms (timeout"
                               f" {1e3 * config.status_timeout_s:g} ms)")
    target = np.zeros(PANDA_JOINTS) if state.mode is GuardMode.STOPPED else np.asarray(
        desired, dtype=float)
    if not np.all(np.isfinite(target)):
        state = replace(state, mode=GuardMode.STOPPED,
                        reason=f"a non-finite desired velocity {list(target)}")
        target = np.zeros(PANDA_JOINTS)
    velocity, acceleration = limit_rate(target, np.array(state.velocity_rad_s),
                                        np.array(state.acceleration_rad_s2),
                                        JointLimits.franka(config.limit_fraction))
    return replace(state, velocity_rad_s=tuple(map(float, velocity)),
                   acceleration_rad_s2=tuple(map(float, acceleration)))


def command_message(state: GuardState, now_s: float) -> lcmt_panda_command:
    """The driver's velocity command for a state."""
    message = lcmt_panda_command()
    message.utime = to_utime(now_s)
    message.num_joint_velocity = PANDA_JOINTS
    message.joint_velocity = list(state.velocity_rad_s)
    message.control_mode_expected = lcmt_panda_status.CONTROL_MODE_VELOCITY
    return message


class PandaGuard(LeafSystem):
    """`panda_status` and `velocity_desired` in; the limited command out, sent over LCM.

    `lcm` is where the commands go (a `DrakeLcmInterface`); a dry run takes none and
    sends nothing. Outputs: `velocity_commanded` (what was, or in a dry run would have
    been, sent) and `guard_state`.
    """

    def __init__(self, config: PandaGuardConfig, lcm=None,
                 channel: str = PANDA_COMMAND_CHANNEL):
        super().__init__()
        config.validate("the guard's config")
        if not config.dry_run and lcm is None:
            raise ValueError("PandaGuard: an LCM to send on, or dry_run: true")
        self._config = config
        self._lcm = None if config.dry_run else lcm
        self._channel = channel
        self._status = self.DeclareAbstractInputPort(
            "panda_status", AbstractValue.Make(lcmt_panda_status()))
        self._desired = self.DeclareVectorInputPort("velocity_desired", PANDA_JOINTS)
        self._state = self.DeclareAbstractState(AbstractValue.Make(GuardState()))
        self.DeclarePeriodicUnrestrictedUpdateEvent(CONTROL_PERIOD_S, 0.0, self._tick)
        self.DeclarePeriodicPublishEvent(CONTROL_PERIOD_S, 0.0, self._send)
        self.DeclareVectorOutputPort("velocity_commanded", PANDA_JOINTS, self._velocity,
                                     {self.abstract_state_ticket(self._state)})
        self.DeclareAbstractOutputPort(
            "guard_state", lambda: AbstractValue.Make(GuardState()),
            lambda context, output: output.set_value(self._current(context)),
            {self.abstract_state_ticket(self._state)})

    def _current(self, context) -> GuardState:
        return context.get_abstract_state(self._state).get_value()

    def _tick(self, context, state) -> EventStatus:
        status = self._status.Eval(context)
        desired = (self._desired.Eval(context) if self._desired.HasValue(context)
                   else np.zeros(PANDA_JOINTS))
        state.get_mutable_abstract_state(self._state).set_value(guard_step(
            self._current(context), context.get_time(), status, desired, self._config))
        return EventStatus.Succeeded()

    def _send(self, context) -> EventStatus:
        current = self._current(context)
        if self._lcm is not None and current.mode in (GuardMode.ACTIVE, GuardMode.STOPPED):
            self._lcm.Publish(self._channel, command_message(current, context.get_time())
                              .encode(), context.get_time())
        return EventStatus.Succeeded()

    def _velocity(self, context, output: BasicVector) -> None:
        output.SetFromVector(np.array(self._current(context).velocity_rad_s))
