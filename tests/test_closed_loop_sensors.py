"""Closed loop from the sensors: colour filter + radar filter, ballistic vs EKF."""

import pytest

from drake_catch.cell import build_cell
from drake_catch.scenario import Scenario

from conftest import SENSOR_SEEDS


@pytest.fixture(scope="module")
def ballistic_outcomes():
    scenario = Scenario()
    scenario.predictor.name = "ballistic"
    cell = build_cell(scenario)
    return [cell.simulate(cell.sample_throw(scenario.throw.distances_m[seed % 2], seed))
            for seed in SENSOR_SEEDS]


def test_both_predictors_catch_some_and_ekf_at_least_as_many(ekf_runs, ballistic_outcomes):
    _, runs = ekf_runs
    ekf_caught = sum(outcome.caught for _, outcome, _, _, _ in runs)
    ballistic_caught = sum(result.outcome.caught for result in ballistic_outcomes)
    assert ballistic_caught >= 1
    assert ekf_caught >= ballistic_caught
    assert ekf_caught >= 1


def test_every_throw_records_its_detections(ballistic_outcomes):
    for result in ballistic_outcomes:
        assert result.perception.detections_camera > 5
        assert result.perception.detections_radar > 5
