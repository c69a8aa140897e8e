"""The guard before a real Panda, against scripted status streams: the rate limits (against
libfranka's published limits and a time-optimal step computed by hand), refusing a robot
in the wrong mode, stopping on a stale status, a dry run that sends nothing, and the same
over Drake's LCM (in memory: `memq://`, no network needed)."""

import math

import numpy as np
import pytest
from drake import lcmt_panda_command, lcmt_panda_status
from hypothesis import given, settings
from hypothesis import strategies as st
from pydrake.lcm import DrakeLcm
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.lcm import LcmInterfaceSystem, LcmSubscriberSystem
from pydrake.systems.primitives import ConstantVectorSource

from drake_catch.franka_limits import (
    JOINT_ACCELERATION_LIMITS_RAD_S2,
    JOINT_JERK_LIMITS_RAD_S3,
    JOINT_VELOCITY_LIMITS_RAD_S,
)
from drake_catch.hardware.panda_guard import (
    PANDA_COMMAND_CHANNEL,
    PANDA_STATUS_CHANNEL,
    GuardMode,
    GuardState,
    JointLimits,
    PandaGuard,
    guard_step,
    limit_rate,
)
from drake_catch.scenario import PandaGuardConfig, ScenarioError

DT = 1e-3
LIMITS = JointLimits.franka()


def status(utime_us: int, control_mode: int = lcmt_panda_status.CONTROL_MODE_VELOCITY,
           robot_mode: int = lcmt_panda_status.kMove, joints: int = 7) -> lcmt_panda_status:
    message = lcmt_panda_status()
    message.utime = utime_us
    message.num_joints = joints
    for name in ("joint_position", "joint_position_desired", "joint_velocity",
                 "joint_velocity_desired", "joint_acceleration_desired", "joint_torque",
                 "joint_torque_desired", "joint_torque_external"):
        setattr(message, name, [0.0] * joints)
    message.control_mode = control_mode
    message.robot_mode = robot_mode
    return message


def run(statuses, desired, config=None, ticks=None):
    """The guard's states, tick by tick: `statuses[k]` is the newest status at tick k."""
    config = config or PandaGuardConfig()
    state, states = GuardState(), []
    for k in range(ticks or len(statuses)):
        state = guard_step(state, k * DT, statuses[min(k, len(statuses) - 1)],
                           np.asarray(desired(k * DT) if callable(desired) else desired),
                           config)
        states.append(state)
    return states


def test_franka_limits_are_libfrankas():
    # libfranka's rate_limiting.h: kMaxJointJerk, kMaxJointAcceleration; the FCI's speeds.
    assert list(JOINT_JERK_LIMITS_RAD_S3) == [7500, 3750, 5000, 6250, 7500, 10000, 10000]
    assert list(JOINT_ACCELERATION_LIMITS_RAD_S2) == [15, 7.5, 10, 12.5, 15, 20, 20]
    assert list(JOINT_VELOCITY_LIMITS_RAD_S) == [2.175] * 4 + [2.61] * 3


def test_a_step_takes_the_time_optimal_jerk_limited_profile():
    # From rest to 1 rad/s: jerk up to a_max, hold, jerk down; with a_max = 7.5 and
    # j = 3750 on joint 2 that is 1 / 7.5 + 7.5 / 3750 = 0.1353 s, with no overshoot.
    v, a, history = np.zeros(7), np.zeros(7), []
    for _ in range(400):
        v, a = limit_rate(np.full(7, 1.0), v, a, LIMITS)
        history.append(v[1])
    history = np.array(history)
    assert history.max() <= 1.0 + 1e-12 and history[-1] == pytest.approx(1.0, abs=1e-12)
    reached = (np.argmax(history >= 1.0 - 1e-9) + 1) * DT
    assert reached == pytest.approx(1 / 7.5 + 7.5 / 3750, abs=2 * DT)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.integers(1, 400), st.lists(
    st.floats(-5.0, 5.0, allow_nan=False), min_size=7, max_size=7)), min_size=1, max_size=8))
def test_no_command_breaks_a_limit_whatever_is_asked(segments):
    v, a = np.zeros(7), np.zeros(7)
    for ticks, desired in segments:
        for _ in range(ticks):
            v_next, a_next = limit_rate(np.array(desired), v, a, LIMITS)
            assert np.all(np.abs(v_next) <= JOINT_VELOCITY_LIMITS_RAD_S)
            assert np.all(np.abs(a_next) <= JOINT_ACCELERATION_LIMITS_RAD_S2 + 1e-9)
            assert np.all(np.abs(a_next - a) / DT <= JOINT_JERK_LIMITS_RAD_S3 * (1 + 1e-9))
            v, a = v_next, a_next


def test_a_robot_in_position_mode_is_refused_and_never_commanded():
    states = run([status(k * 1000, control_mode=lcmt_panda_status.CONTROL_MODE_POSITION)
                  for k in range(20)], desired=np.full(7, 0.5))
    assert all(s.mode is GuardMode.REFUSED for s in states)
    assert "control mode 1, expected velocity (2)" in states[0].reason
    assert all(s.velocity_rad_s == (0.0,) * 7 for s in states)


@pytest.mark.parametrize(("message", "reason"), [
    (status(1000, robot_mode=lcmt_panda_status.kReflex), "robot is in mode 4, expected kMove"),
    (status(1000, robot_mode=lcmt_panda_status.kIdle), "robot is in mode 1"),
    (status(1000, joints=6), "the status has 6 joints, expected 7"),
])
def test_a_status_that_is_not_the_expected_one_is_refused(message, reason):
    assert reason in run([message], desired=np.zeros(7))[0].reason


def test_a_reflex_mid_motion_refuses_from_then_on():
    statuses = [status(k * 1000) for k in range(50)]
    statuses += [status(k * 1000, robot_mode=lcmt_panda_status.kReflex) for k in range(50, 60)]
    statuses += [status(k * 1000) for k in range(60, 80)]  # back in kMove: still refused
    states = run(statuses, desired=np.full(7, 0.3))
    assert states[49].mode is GuardMode.ACTIVE and max(states[49].velocity_rad_s) > 0.1
    assert all(s.mode is GuardMode.REFUSED for s in states[50:])


def test_before_the_first_status_it_waits_and_commands_nothing():
    states = run([lcmt_panda_status()] * 30, desired=np.full(7, 0.5))
    assert all(s.mode is GuardMode.WAITING and s.velocity_rad_s == (0.0,) * 7 for s in states)


def test_a_stale_status_stops_the_arm_within_the_limits():
    # Statuses for 200 ms while the command ramps to 1 rad/s, then none: after the 5 ms
    # timeout the command ramps to zero at the limits and stays there.
    statuses = [status(k * 1000) for k in range(200)]
    states = run(statuses, desired=np.full(7, 1.0), ticks=600)
    assert states[199].mode is GuardMode.ACTIVE
    stopped = next(k for k, s in enumerate(states) if s.mode is GuardMode.STOPPED)
    assert stopped == 199 + 6  # the first tick more than 5 ms after the last status
    assert "no status for 6.0 ms (timeout 5 ms)" in states[stopped].reason
    v = np.array([s.velocity_rad_s for s in states])
    assert np.all(np.abs(np.diff(v, 2, axis=0)) / DT ** 2 <= JOINT_JERK_LIMITS_RAD_S3 * 1.0001)
    assert np.all(v[-1] == 0.0)
    # Joint 2 at 1 rad/s stops in 1 / 7.5 + 7.5 / 3750 s.
    halt = np.argmax(v[stopped:, 1] == 0.0) * DT
    assert halt == pytest.approx(1 / 7.5 + 7.5 / 3750, abs=2 * DT)


def test_a_non_finite_desired_velocity_stops_the_arm():
    desired = np.array([0.1, math.nan, 0, 0, 0, 0, 0])
    state = run([status(k * 1000) for k in range(3)], desired=desired)[-1]
    assert state.mode is GuardMode.STOPPED and "non-finite" in state.reason


def test_the_limit_fraction_tightens_the_limits():
    config = PandaGuardConfig(limit_fraction=0.25)
    states = run([status(k * 1000) for k in range(600)], desired=np.full(7, 3.0),
                 config=config)
    v = np.array([s.velocity_rad_s for s in states])
    assert np.all(np.abs(v) <= 0.25 * JOINT_VELOCITY_LIMITS_RAD_S)
    assert np.abs(np.diff(v, axis=0) / DT).max(axis=0) == pytest.approx(
        0.25 * JOINT_ACCELERATION_LIMITS_RAD_S2, rel=1e-6)


@pytest.mark.parametrize(("config", "message"), [
    (PandaGuardConfig(status_timeout_s=0.0), "panda_guard.status_timeout_s = 0.0"),
    (PandaGuardConfig(limit_fraction=1.5), "panda_guard.limit_fraction = 1.5, expected a share"),
])
def test_bad_configs_are_refused_naming_the_key(config, message):
    with pytest.raises(ScenarioError, match=message):
        config.validate("hardware.yaml")


def lcm_cell(lcm: DrakeLcm, config: PandaGuardConfig):
    """A status subscriber, the guard and a constant desired velocity, on one LCM."""
    builder = DiagramBuilder()
    builder.AddSystem(LcmInterfaceSystem(lcm))
    subscriber = builder.AddSystem(LcmSubscriberSystem.Make(
        PANDA_STATUS_CHANNEL, lcmt_panda_status, lcm))
    guard = builder.AddSystem(PandaGuard(config, None if config.dry_run else lcm))
    desired = builder.AddSystem(ConstantVectorSource(np.full(7, 0.4)))
    builder.Connect(subscriber.get_output_port(), guard.GetInputPort("panda_status"))
    builder.Connect(desired.get_output_port(), guard.GetInputPort("velocity_desired"))
    diagram = builder.Build()
    return diagram, guard


def drive(lcm: DrakeLcm, diagram, statuses_until_s: float, until_s: float,
          control_mode: int = lcmt_panda_status.CONTROL_MODE_VELOCITY):
    """Publishes a status every millisecond until `statuses_until_s`; the commands seen."""
    received = []
    lcm.Subscribe(PANDA_COMMAND_CHANNEL, lambda data: received.append(
        lcmt_panda_command.decode(data)))
    simulator = Simulator(diagram)
    for k in range(int(round(until_s / DT))):
        if k * DT < statuses_until_s:
            lcm.Publish(PANDA_STATUS_CHANNEL, status((k + 1) * 1000, control_mode).encode())
        simulator.AdvanceTo((k + 1) * DT)
        lcm.HandleSubscriptions(0)
    return received, simulator.get_context()


def test_over_lcm_the_guard_commands_then_stops_when_the_status_ends():
    lcm = DrakeLcm("memq://")
    diagram, guard = lcm_cell(lcm, PandaGuardConfig())
    received, context = drive(lcm, diagram, statuses_until_s=0.2, until_s=0.4)
    state = guard.GetOutputPort("guard_state").Eval(guard.GetMyContextFromRoot(context))
    assert state.mode is GuardMode.STOPPED
    assert len(received) > 300
    assert all(m.control_mode_expected == lcmt_panda_status.CONTROL_MODE_VELOCITY
               and m.num_joint_velocity == 7 for m in received)
    peak = max(max(m.joint_velocity) for m in received)
    assert peak == pytest.approx(0.4, abs=1e-9)
    assert list(received[-1].joint_velocity) == [0.0] * 7


def test_over_lcm_a_robot_in_torque_mode_gets_no_command():
    lcm = DrakeLcm("memq://")
    diagram, guard = lcm_cell(lcm, PandaGuardConfig())
    received, context = drive(lcm, diagram, 0.1, 0.1,
                              control_mode=lcmt_panda_status.CONTROL_MODE_TORQUE)
    assert received == []
    state = guard.GetOutputPort("guard_state").Eval(guard.GetMyContextFromRoot(context))
    assert state.mode is GuardMode.REFUSED


def test_a_dry_run_computes_the_commands_and_sends_none():
    lcm = DrakeLcm("memq://")
    diagram, guard = lcm_cell(lcm, PandaGuardConfig(dry_run=True))
    received, context = drive(lcm, diagram, 0.2, 0.2)
    assert received == []
    commanded = guard.GetOutputPort("velocity_commanded").Eval(
        guard.GetMyContextFromRoot(context))
    np.testing.assert_allclose(commanded, 0.4, atol=1e-9)


def test_a_guard_that_would_send_needs_an_lcm():
    with pytest.raises(ValueError, match="an LCM to send on, or dry_run: true"):
        PandaGuard(PandaGuardConfig())
