"""Shared fixtures and helpers: one built catching cell per test session (building takes
~0.2 s, but its home-posture IK and simulator are reused), and one way to simulate a seed."""

import pytest

from drake_catch.cell import build_cell
from drake_catch.experiments.seeds import distance_for_seed
from drake_catch.scenario import Scenario


@pytest.fixture(scope="session")
def default_cell():
    return build_cell(Scenario())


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
    scenario = Scenario()
    scenario.predictor.name = "ekf"
    cell = build_cell(scenario)
    runs = []
    for seed in SENSOR_SEEDS:
        throw = throw_for_seed(cell, seed)
        runs.append((throw, *run_recording_radar(cell, throw)))
    return cell, runs
