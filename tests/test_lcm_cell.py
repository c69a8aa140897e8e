"""The cell split in two over LCM: protocol, simulated driver, and the closed loop.

The closed-loop tests run the station and the catcher in this process on Drake's
in-memory LCM (`memq://`, the code path of UDP multicast without the network); the
two-process test (slow) runs the catcher as `drake-catch catcher` on the loopback
interface, and is skipped, saying so, on a machine whose multicast does not loop back.
"""

import math
import subprocess
import sys

import numpy as np
import pytest
from drake import lcmt_panda_command, lcmt_panda_status, lcmt_scope
from pydrake.lcm import DrakeLcm
from pydrake.systems.analysis import Simulator

from drake_catch.cell import build_cell
from drake_catch.commands.lcm_cell import stop_catcher_process
from drake_catch.contracts import InterceptEstimate, NoEstimate, OutOfViewFrame
from drake_catch.control.cell_control import plan_arm
from drake_catch.franka_limits import CONTROL_PERIOD_S
from drake_catch.hardware.messages import MessageError
from drake_catch.lcm_cell.catcher import build_catcher, check_catcher_scenario
from drake_catch.lcm_cell.link import CatcherLink, StationLink, tick_index
from drake_catch.lcm_cell.protocol import (
    frame_from_message,
    frame_message,
    intercept_from_message,
    intercept_message,
    is_new_frame,
)
from drake_catch.lcm_cell.simulated_driver import SimulatedPandaDriver
from drake_catch.lcm_cell.station import build_station
from drake_catch.lcm_cell.streams import sensor_streams
from drake_catch.scenario import PandaGuardConfig, Scenario, ScenarioError, load_scenario
from tests.cli_runner import assert_one_line_error, run_cli, run_main

LOOPBACK_URL = "udpm://239.241.129.93:20186?ttl=0&recv_buf_size=4194304"
SEED, DISTANCE_M = 3, 6.70  # tuning block


def ekf_scenario(**judge) -> Scenario:
    scenario = Scenario()
    scenario.predictor.name = "ekf"
    for key, value in judge.items():
        setattr(scenario.judge, key, value)
    return scenario


# The protocol.

def test_an_estimate_crosses_as_nine_numbers_and_back():
    estimate = InterceptEstimate("ekf", 0.8, 0.95, (0.12, -0.05), 1.01, (0.1, -4.4, -4.3))
    message = lcmt_scope.decode(intercept_message(800000, estimate).encode())
    assert message.utime == 800000
    assert intercept_from_message(message, "ekf") == estimate
    without = InterceptEstimate("ekf", 0.8, 0.95, (0.12, -0.05), 1.01)
    assert intercept_from_message(intercept_message(1, without), "ekf") == without
    assert isinstance(intercept_from_message(intercept_message(1, NoEstimate()), "ekf"),
                      NoEstimate)


def test_a_short_intercept_message_is_refused_naming_its_size():
    message = lcmt_scope()
    message.size, message.value = 3, [1.0, 2.0, 3.0]
    with pytest.raises(MessageError, match="holds 3 values, expected 0 or 9"):
        intercept_from_message(message, "ekf")


def test_a_frame_the_camera_did_not_render_crosses_as_no_images():
    frame = OutOfViewFrame(capture_time_s=0.4, index=12)
    assert frame_from_message(frame_message(frame)) == frame
    assert is_new_frame(frame, None)
    assert not is_new_frame(frame, OutOfViewFrame(0.4, 12))
    assert is_new_frame(OutOfViewFrame(0.433, 13), frame)


def test_a_status_utime_names_its_tick():
    assert [tick_index(round(k * CONTROL_PERIOD_S * 1e6)) for k in (0, 1, 999, 1594)] == [
        0, 1, 999, 1594]


# The simulated driver.

def driver_context(driver: SimulatedPandaDriver, command: lcmt_panda_command):
    simulator = Simulator(driver)
    context = simulator.get_mutable_context()
    driver.GetInputPort("panda_command").FixValue(context, command)
    driver.GetInputPort("panda_state").FixValue(context, np.zeros(14))
    driver.GetInputPort("torque_commanded").FixValue(context, np.arange(7.0))
    driver.GetInputPort("torque_external").FixValue(context, np.zeros(7))
    return simulator


def velocity_command(velocity, mode=lcmt_panda_status.CONTROL_MODE_VELOCITY):
    command = lcmt_panda_command()
    command.utime, command.num_joint_velocity = 1000, len(velocity)
    command.joint_velocity = list(velocity)
    command.control_mode_expected = mode
    return command


def step(simulator, ticks: int):
    """`ticks` periodic updates: those at 0, 1, ..., ticks - 1 periods."""
    simulator.AdvanceTo(ticks * CONTROL_PERIOD_S)
    return simulator.get_context()


def test_the_driver_integrates_a_velocity_command_as_diff_ik_does():
    q_home = np.linspace(-0.5, 0.5, 7)
    driver = SimulatedPandaDriver(q_home)
    velocity = np.array([0.3, -0.2, 0.1, 0.0, 0.5, -0.4, 1.0])
    context = step(driver_context(driver, velocity_command(velocity)), 10)
    desired = driver.GetOutputPort("desired_state").Eval(context)
    np.testing.assert_allclose(desired[:7], q_home + 10 * CONTROL_PERIOD_S * velocity,
                               atol=1e-12)
    np.testing.assert_allclose(desired[7:], velocity)
    status = driver.GetOutputPort("panda_status").Eval(context)
    assert (status.num_joints, status.control_mode, status.robot_mode) == (
        7, lcmt_panda_status.CONTROL_MODE_VELOCITY, lcmt_panda_status.kMove)
    assert status.control_command_success_rate == 1.0
    assert status.joint_torque == list(np.arange(7.0))


def test_the_driver_does_not_follow_a_command_for_another_mode():
    q_home = np.zeros(7)
    driver = SimulatedPandaDriver(q_home)
    context = step(driver_context(driver, velocity_command(
        np.ones(7), mode=lcmt_panda_status.CONTROL_MODE_POSITION)), 5)
    np.testing.assert_array_equal(driver.GetOutputPort("desired_state").Eval(context),
                                  np.zeros(14))
    assert driver.GetOutputPort("panda_status").Eval(context).control_command_success_rate == 0


def test_no_command_yet_holds_the_arm_and_is_not_a_refusal():
    driver = SimulatedPandaDriver(np.ones(7))
    context = step(driver_context(driver, lcmt_panda_command()), 3)
    np.testing.assert_array_equal(driver.GetOutputPort("desired_state").Eval(context)[:7],
                                  np.ones(7))
    assert driver.GetOutputPort("panda_status").Eval(context).control_command_success_rate == 1


# Which streams, and which pipelines a catcher can run.

@pytest.mark.parametrize(("localizer", "radar", "side", "expected"), [
    ("colour", True, False, ("camera", "radar")),
    ("colour", False, True, ("camera", "side_camera")),
    ("cnn", True, False, ("camera", "radar")),
])
def test_the_station_and_the_in_process_cell_have_the_same_sensors(localizer, radar, side,
                                                                   expected):
    scenario = ekf_scenario()
    scenario.perception.localizer, scenario.perception.radar = localizer, radar
    scenario.perception.side_camera = side
    assert sensor_streams(scenario) == expected
    names = {system.get_name() for system in build_cell(scenario).diagram.GetSystems()}
    assert ("radar" in names) == ("radar" in expected)
    assert ("side_camera_model" in names) == ("side_camera" in expected)


def test_a_catcher_refuses_the_oracle_which_reads_the_simulators_truth():
    with pytest.raises(ScenarioError, match="'oracle' reads the simulator's truth"):
        check_catcher_scenario(Scenario())


def test_a_catcher_refuses_a_cell_without_sensors():
    scenario = ekf_scenario()
    scenario.perception.localizer = "none"
    with pytest.raises(ScenarioError, match="sees the world only through its sensors"):
        check_catcher_scenario(scenario)


# The closed loop, in this process.

@pytest.fixture(scope="module")
def in_process_and_over_lcm():
    scenario = ekf_scenario()
    cell = build_cell(scenario)
    throw = cell.sample_throw(DISTANCE_M, SEED)
    direct = cell.simulate(throw)
    lcm = DrakeLcm("memq://")
    catcher = CatcherLink(build_catcher(scenario, PandaGuardConfig(), lcm), lcm)
    station = StationLink(build_station(scenario), lcm)
    over_lcm = station.run(station.station.sample_throw(DISTANCE_M, SEED))
    lcm.HandleSubscriptions(0)
    return direct, over_lcm, catcher.throws


def test_a_seeded_throw_over_lcm_ends_as_in_one_diagram(in_process_and_over_lcm):
    direct, over_lcm, _ = in_process_and_over_lcm
    assert over_lcm.outcome.outcome == direct.outcome.outcome == "caught"
    # The guard's one-tick delay and its jerk limit are all that differ.
    assert abs(over_lcm.outcome.miss_distance_m - direct.outcome.miss_distance_m) < 0.005
    assert math.isclose(over_lcm.outcome.time_of_flight_s, direct.outcome.time_of_flight_s,
                        abs_tol=2e-3)
    estimate = over_lcm.final_estimate
    assert isinstance(estimate, InterceptEstimate)
    assert math.dist(estimate.point_m, direct.perception.final_intercept_xy_m) < 0.01


def test_every_tick_is_answered_and_commanded(in_process_and_over_lcm):
    _, over_lcm, catcher_throws = in_process_and_over_lcm
    link = over_lcm.link.summary()
    assert link["missed_ticks"] == 0
    assert link["commands_received"] == link["ticks"] > 1000
    assert link["frames_sent"] > 30
    (catcher,) = catcher_throws
    assert catcher["seed"] == SEED and catcher["ticks"] == link["ticks"]
    # The estimate reaches a command after the paper's latency, 128-176 ms, and more.
    assert catcher["estimates"] >= 1
    assert 0.128 <= 1e-3 * catcher["capture_to_command_ms"]["median"] < 0.5


def test_a_dry_run_sends_nothing_and_the_arm_stays_home():
    scenario = ekf_scenario(timeout_s=0.6)
    lcm = DrakeLcm("memq://")
    CatcherLink(build_catcher(scenario, PandaGuardConfig(dry_run=True), lcm), lcm)
    station = StationLink(build_station(scenario), lcm)
    result = station.run(station.station.sample_throw(DISTANCE_M, SEED))
    assert result.link.commands_received == 0
    assert result.link.summary()["missed_ticks"] == result.link.ticks > 500
    context = station.station.simulator().get_context()
    status = station.station.diagram.GetOutputPort("panda_status").Eval(context)
    np.testing.assert_allclose(status.joint_position, plan_arm(scenario).q_home, atol=2e-3)


# The command line.

def test_station_and_catcher_refuse_an_in_memory_lcm():
    for command in ("station", "catcher"):
        assert_one_line_error(run_main(command, "--lcm", "memq://"), "memq://")


def test_a_bad_lcm_url_and_a_missing_guard_file_are_named(tmp_path):
    assert_one_line_error(run_main("catcher", "--lcm", "tcp://host"), "tcp://host")
    assert_one_line_error(run_main("catcher", "--guard", str(tmp_path / "guard.yaml")),
                          "guard.yaml: no such guard file")
    bad = tmp_path / "bad_guard.yaml"
    bad.write_text("limit_fraction: 1.5\n")
    assert_one_line_error(run_main("catcher", "--guard", str(bad)), "limit_fraction = 1.5")


def test_simulate_over_lcm_refuses_the_oracle_and_a_playback(tmp_path):
    assert_one_line_error(run_main("simulate", "--lcm", "memq://"), "'oracle' reads")
    assert_one_line_error(run_main("simulate", "--lcm", "memq://", "--predictor", "ekf",
                                   "--html", str(tmp_path / "p.html")), "--html")


def test_a_station_with_no_catcher_says_so_and_exits_1():
    result = run_cli("-q", "station", "--lcm", LOOPBACK_URL.replace("20186", "20187"), "--scenario",
                     "examples/scenarios/identified_flight.yaml", "--answer-timeout-s", "1")
    assert result.returncode == 1, result.stderr
    assert "no 'ready'" in result.stderr and "Traceback" not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


def short_scenario(tmp_path) -> str:
    """colour + EKF, judged for 0.3 s only: the command's path, not a whole throw."""
    path = tmp_path / "short.yaml"
    path.write_text("predictor:\n  name: ekf\njudge:\n  timeout_s: 0.3\n")
    return str(path)


def test_simulate_over_an_in_memory_lcm_runs_both_in_this_process(tmp_path):
    import json
    result = run_main("simulate", "--lcm", "memq://", "--scenario", short_scenario(tmp_path),
                      "--json")
    assert result.returncode == 0, result.stderr
    payload = json.loads(result.stdout)
    (throw,) = payload["throws"]
    assert throw["link"]["ticks"] >= 300 and throw["link"]["missed_ticks"] == 0
    assert throw["outcome"] == "timeout"
    (catcher,) = payload["catcher"]
    assert catcher["ticks"] == throw["link"]["ticks"]


# Two processes on the loopback interface.

def multicast_loops_back(url: str) -> bool:
    sender, receiver = DrakeLcm(url), DrakeLcm(url)
    got = []
    receiver.Subscribe("DRAKE_CATCH_PROBE", got.append)
    sender.Publish("DRAKE_CATCH_PROBE", b"probe")
    for _ in range(20):
        receiver.HandleSubscriptions(50)
        if got:
            return True
    return False


@pytest.mark.slow
def test_station_and_catcher_in_two_processes_end_a_throw_as_one_diagram(
        in_process_and_over_lcm, tmp_path):
    if not multicast_loops_back(LOOPBACK_URL):
        pytest.skip("UDP multicast does not loop back here (no route for 224.0.0.0/4): the"
                    " in-memory LCM tests above cover the same code path in one process")
    direct, _, _ = in_process_and_over_lcm
    scenario_path = tmp_path / "ekf.yaml"
    scenario_path.write_text("predictor:\n  name: ekf\n")
    catcher = subprocess.Popen(
        [sys.executable, "-m", "drake_catch", "catcher", "--scenario", str(scenario_path),
         "--lcm", LOOPBACK_URL, "--json", "--idle-timeout-s", "300"],
        stdout=subprocess.PIPE, text=True)
    try:
        lcm = DrakeLcm(LOOPBACK_URL)
        station = StationLink(build_station(load_scenario(scenario_path)), lcm,
                              catcher_alive=lambda: catcher.poll() is None)
        station.wait_for_catcher()
        result = station.run(station.station.sample_throw(DISTANCE_M, SEED))
        out = stop_catcher_process(station, catcher)
    finally:
        if catcher.poll() is None:
            catcher.kill()
    assert catcher.returncode == 0
    assert result.outcome.outcome == direct.outcome.outcome
    assert abs(result.outcome.miss_distance_m - direct.outcome.miss_distance_m) < 0.005
    assert result.link.summary()["missed_ticks"] == 0
    assert '"seed": 3' in out


# Real time: the catcher against a driver that does not wait for it.

class TickingClock:
    """A wall clock that moves one millisecond each time it is read."""

    def __init__(self):
        self.now_s = 0.0

    def __call__(self) -> float:
        self.now_s += CONTROL_PERIOD_S
        return self.now_s


def home_status(robot_mode=lcmt_panda_status.kMove) -> lcmt_panda_status:
    status = lcmt_panda_status()
    status.utime, status.num_joints = 1_700_000_000_000_000, 7
    for name in ("joint_velocity", "joint_position_desired", "joint_velocity_desired",
                 "joint_acceleration_desired", "joint_torque", "joint_torque_desired",
                 "joint_torque_external"):
        setattr(status, name, [0.0] * 7)
    status.joint_position = list(plan_arm(ekf_scenario()).q_home)
    status.control_mode = lcmt_panda_status.CONTROL_MODE_VELOCITY
    status.robot_mode = robot_mode
    return status


def realtime_run(status: lcmt_panda_status):
    lcm = DrakeLcm("memq://")
    commands = []
    lcm.Subscribe("PANDA_COMMAND", lambda data: commands.append(
        lcmt_panda_command.decode(data)))
    catcher = build_catcher(ekf_scenario(), PandaGuardConfig(), lcm)
    link = CatcherLink(catcher, lcm)
    lcm.Publish("PANDA_STATUS", status.encode())
    link.serve_realtime(seed=0, duration_s=0.02, clock=TickingClock())
    lcm.HandleSubscriptions(0)
    state = catcher.diagram.GetOutputPort("guard_state").Eval(catcher.simulator().get_context())
    return state, commands


def test_a_silent_driver_stops_the_arm_by_the_wall_clock():
    state, commands = realtime_run(home_status())
    assert state.mode.name == "STOPPED" and "no status for" in state.reason
    assert len(commands) >= 10  # the ramp to zero is still sent
    np.testing.assert_allclose(commands[-1].joint_velocity, 0.0, atol=1e-9)


def test_a_robot_not_in_move_mode_gets_no_command_at_all():
    state, commands = realtime_run(home_status(robot_mode=lcmt_panda_status.kIdle))
    assert state.mode.name == "REFUSED" and "expected kMove" in state.reason
    assert commands == []


def test_in_real_time_the_streams_count_from_the_first_status():
    from drake_catch.contracts import RadarFrame, RadarPoint
    from drake_catch.hardware.messages import radar_frame_message
    lcm = DrakeLcm("memq://")
    catcher = build_catcher(ekf_scenario(), PandaGuardConfig(dry_run=True), lcm)
    link = CatcherLink(catcher, lcm)
    status = home_status()
    early = radar_frame_message(RadarFrame(0.0, 4, (RadarPoint(0.1, 2.0, 0.3, -4.0, 20.0),)))
    early.utime = status.utime - 3000  # before the robot's first status: dropped
    late = radar_frame_message(RadarFrame(0.0, 5, (RadarPoint(0.1, 2.0, 0.3, -4.0, 20.0),)))
    late.utime = status.utime + 5000
    lcm.Publish("DRAKE_CATCH_IWR1443", early.encode())
    lcm.Publish("PANDA_STATUS", status.encode())
    lcm.Publish("DRAKE_CATCH_IWR1443", late.encode())
    link.serve_realtime(seed=0, duration_s=0.003, clock=TickingClock())
    frame = catcher.diagram.GetInputPort("radar").Eval(catcher.simulator().get_context())
    assert (frame.index, frame.capture_time_s) == (5, 0.005)


@pytest.mark.slow
def test_simulate_over_udp_starts_its_catcher_in_a_second_process(tmp_path):
    import json
    if not multicast_loops_back(LOOPBACK_URL):
        pytest.skip("UDP multicast does not loop back here (no route for 224.0.0.0/4): "
                    "test_simulate_over_an_in_memory_lcm_runs_both_in_this_process covers it")
    result = run_cli("simulate", "--lcm", LOOPBACK_URL.replace("20186", "20188"),
                     "--scenario", short_scenario(tmp_path), "--json")
    assert result.returncode == 0, result.stderr
    payload = json.loads(result.stdout)
    assert payload["throws"][0]["link"]["missed_ticks"] == 0
    assert payload["catcher"][0]["ticks"] == payload["throws"][0]["link"]["ticks"]
