"""Shared fixtures and helpers: one built catching cell per test session (building takes
~0.2 s, but its home-posture IK and simulator are reused), and one way to simulate a seed."""

import pytest

from drake_catch.cell import build_cell
from drake_catch.scenario import Scenario
from drake_catch.seeds import distance_for_seed


def without_robot_safety(scenario: Scenario) -> Scenario:
    """The scenario with judge.robot_safety off, for tests of the catch itself.

    Perception, prediction and the arm are tested on whether the toy ends at rest in the
    basket; whether a Panda at the ROS 2 driver's collision thresholds survives the impact
    (with the default sprung basket it does; with the paper's rigid cup the impact is 3-5
    times the 40 N threshold) is tested in test_robot_safety.py, test_judge.py,
    test_basket_mount.py and test_closed_loop.py.
    """
    scenario.judge.robot_safety = False
    return scenario


@pytest.fixture(scope="session")
def default_cell():
    """The default scenario without the robot's safety layer (see without_robot_safety)."""
    return build_cell(without_robot_safety(Scenario()))


# Session fixtures that take minutes to build: under pytest-xdist's `--dist loadgroup`
# (the README's test command) every test that uses one runs on the same worker, so each
# is built once. Other tests are grouped by module, so module fixtures are built once too.
_SHARED_FIXTURES = ("ekf_runs", "default_cell")


def pytest_collection_modifyitems(config, items):
    for item in items:
        shared = [name for name in _SHARED_FIXTURES if name in getattr(item, "fixturenames", ())]
        group = shared[0] if shared else item.nodeid.split("::")[0]
        item.add_marker(pytest.mark.xdist_group(group))


SENSOR_SEEDS = range(20)


def throw_for_seed(cell, seed: int):
    """Seed `seed`'s throw, from the distance the CLI and the experiments give it."""
    return cell.sample_throw(distance_for_seed(seed, cell.scenario.throw.distances_m), seed)


def simulate_seed(cell, seed: int, observer=None):
    """The ThrowResult of seed `seed`, through CatchCell.simulate like every other caller."""
    return cell.simulate(throw_for_seed(cell, seed), observer=observer)


def run_recording_radar(cell, throw):
    """CatchCell.simulate, keeping every radar frame and the radar filter's pick of it."""
    radar = cell.diagram.GetSubsystemByName("radar")
    radar_filter = cell.diagram.GetSubsystemByName("radar_filter")
    frames, picks = [], []

    def keep_new_frames(root):
        frame = radar.GetOutputPort("radar_frame").Eval(radar.GetMyContextFromRoot(root))
        if frames and frames[-1].index == frame.index:
            return
        frames.append(frame)
        picks.append(radar_filter.GetOutputPort("detection").Eval(
            radar_filter.GetMyContextFromRoot(root)))

    result = cell.simulate(throw, observer=keep_new_frames)
    return result.outcome, frames, picks, cell.final_track(cell.simulator().get_context())


@pytest.fixture(scope="session")
def ekf_runs():
    """The default scenario with the EKF: seeded throws, with radar frames and tracks."""
    scenario = without_robot_safety(Scenario())
    scenario.predictor.name = "ekf"
    cell = build_cell(scenario)
    runs = []
    for seed in SENSOR_SEEDS:
        throw = throw_for_seed(cell, seed)
        runs.append((throw, *run_recording_radar(cell, throw)))
    return cell, runs
