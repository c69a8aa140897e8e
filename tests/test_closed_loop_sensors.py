"""Closed loop from the sensors: colour filter + radar filter, ballistic vs EKF."""

from pathlib import Path

import numpy as np
import pytest

from drake_catch.cell import build_cell
from drake_catch.scenario import Scenario, load_scenario
from tests.simulation import SENSOR_SEEDS, simulate_seed, without_robot_safety

pytestmark = pytest.mark.slow  # minutes of simulation: CI's slow stage

SCENARIOS = Path(__file__).resolve().parent.parent / "examples" / "scenarios"


# The ballistic fit on the first half of the EKF's seeds: it catches 1 of these 10 (2 of
# all 20, measured this stop): ten part it from the EKF as clearly, for a minute less.
BALLISTIC_SEEDS = SENSOR_SEEDS[:10]


@pytest.fixture(scope="module")
def ballistic_outcomes():
    scenario = without_robot_safety(Scenario())
    scenario.predictor.name = "ballistic"
    cell = build_cell(scenario)
    return [simulate_seed(cell, seed) for seed in BALLISTIC_SEEDS]


def test_the_ekf_catches_near_its_measured_rate_and_far_more_than_the_ballistic_fit(
        ekf_runs, ballistic_outcomes):
    _, runs = ekf_runs
    ekf_caught = sum(outcome.caught for _, outcome, _, _, _ in runs)
    ballistic_caught = sum(result.outcome.caught for result in ballistic_outcomes)
    # Measured: the EKF 18 of its 20 seeds (drake-catch 0.3.0 to 0.5.0), the ballistic fit
    # 1 of its 10. At most two catches below, and the ballistic fit at most two above.
    assert ekf_caught >= 16
    assert ballistic_caught <= 3
    assert ekf_caught / len(runs) >= ballistic_caught / len(ballistic_outcomes) + 0.5


def test_every_throw_records_its_detections(ballistic_outcomes):
    for result in ballistic_outcomes:
        assert result.perception.detections_camera > 5
        assert result.perception.detections_radar > 5


def test_sensors_that_cannot_see_the_throw_do_not_crash_the_cell():
    """Both sensors look at the floor: no detections, no estimate, the arm stays home
    (its joints never move faster than the joint controller's settling), and the judge
    still decides the throw."""
    scenario = Scenario()
    scenario.predictor.name = "ekf"
    scenario.camera.pitch_deg = -80.0
    scenario.radar.pitch_deg = -80.0
    scenario.radar.ghost_points_mean = 0.0
    cell = build_cell(scenario)
    result = cell.simulate(cell.sample_throw(5.12, 3))
    assert result.perception.detections_camera == 0
    assert result.perception.final_intercept_xy_m is None
    assert result.outcome.time_to_goal_s is None  # no goal was ever published
    assert max(result.outcome.peak_joint_speed_ratio_in_flight) < 0.02
    # The throw aims at the home position, so it may land in the still basket; either
    # way the judge decided it before the timeout.
    assert result.outcome.decided_time_s < cell.scenario.judge.timeout_s


IDENTIFIED_SEEDS = range(10)


def test_the_ekf_with_the_identified_flight_catches_near_its_measured_rate():
    """The flight model `identify-flight` measured (identified_flight.yaml) in the closed
    loop on fixed test seeds: catches and the final estimate's median error near what
    they were measured to be."""
    scenario = without_robot_safety(load_scenario(SCENARIOS / "identified_flight.yaml"))
    scenario.predictor.name = "ekf"
    cell = build_cell(scenario)
    results = [simulate_seed(cell, seed) for seed in IDENTIFIED_SEEDS]
    caught = sum(result.outcome.caught for result in results)
    errors = [result.perception.final_intercept_error_m for result in results]
    print(f"\nidentified flight: caught {caught}/10, final error median {np.median(errors):.4f} m")
    assert None not in errors
    # Measured on these seeds (drake-catch 0.9.0): 9 of 10 caught, 2.68 cm. At most one
    # catch fewer, at most a quarter more error.
    assert caught >= 8
    assert np.median(errors) <= 1.25 * 0.0268
