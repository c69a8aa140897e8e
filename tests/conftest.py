"""Shared fixtures: one built catching cell per test session (building takes ~0.2 s,
but its home-posture IK and simulator are reused)."""

import pytest

from drake_catch.cell import build_cell
from drake_catch.scenario import Scenario


@pytest.fixture(scope="session")
def default_cell():
    return build_cell(Scenario())


SENSOR_SEEDS = range(20)


def run_recording_radar(cell, throw):
    """Simulates a throw like CatchCell.simulate, keeping every radar frame."""
    cell.reset(throw)
    simulator = cell.simulator()
    simulator.Initialize()
    radar = cell.diagram.GetSubsystemByName("radar")
    radar_filter = cell.diagram.GetSubsystemByName("radar_filter")
    frames, picks = [], []
    period = 1.0 / cell.scenario.radar.fps
    t = 0.0
    while not cell.judge.decided(cell.judge.GetMyContextFromRoot(simulator.get_context())):
        t += period
        simulator.AdvanceTo(min(t, cell.scenario.judge.timeout_s + 0.01))
        root = simulator.get_context()
        frame = radar.GetOutputPort("radar_frame").Eval(radar.GetMyContextFromRoot(root))
        frames.append(frame)
        picks.append(radar_filter.GetOutputPort("detection").Eval(
            radar_filter.GetMyContextFromRoot(root)))
        if t > cell.scenario.judge.timeout_s:
            break
    root = simulator.get_context()
    outcome = cell.judge.outcome(cell.judge.GetMyContextFromRoot(root))
    return outcome, frames, picks, cell.final_track(root)


@pytest.fixture(scope="session")
def ekf_runs():
    """The default scenario with the EKF: seeded throws, with radar frames and tracks."""
    scenario = Scenario()
    scenario.predictor.name = "ekf"
    cell = build_cell(scenario)
    runs = []
    for seed in SENSOR_SEEDS:
        throw = cell.sample_throw(scenario.throw.distances_m[seed % 2], seed)
        runs.append((throw, *run_recording_radar(cell, throw)))
    return cell, runs
