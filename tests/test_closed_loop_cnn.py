"""The learned pipeline in the closed loop, and every localiser x predictor from the CLI."""

import json
import subprocess
import sys

import pytest

from drake_catch.cell import build_cell
from drake_catch.scenario import Scenario

from conftest import simulate_seed

CNN_SEEDS = range(6)


def test_cnn_localiser_and_cnn_predictor_catch_seeded_throws(record_property):
    """Both CNNs in the loop catch some throws (measured: 9 of seeds 0-19; the CNN
    localiser's 12-15 cm errors are larger than the colour filter's the predictor was
    trained on)."""
    scenario = Scenario()
    scenario.predictor.name = "cnn"
    scenario.perception.localizer = "cnn"
    cell = build_cell(scenario)
    results = [simulate_seed(cell, seed) for seed in CNN_SEEDS]
    caught = sum(result.outcome.caught for result in results)
    record_property("caught", f"{caught}/{len(results)}")
    print(f"\ncnn + cnn caught {caught}/{len(results)}:",
          [(r.outcome.outcome, r.perception.detections_camera) for r in results])
    assert all(result.perception.detections_camera > 3 for result in results)
    assert caught >= 1


@pytest.mark.parametrize("localizer, predictor", [
    ("colour", "ballistic"), ("colour", "cnn"), ("cnn", "ballistic"), ("cnn", "cnn")])
def test_every_localiser_and_predictor_pair_runs_from_the_cli(localizer, predictor):
    result = subprocess.run(
        [sys.executable, "-m", "drake_catch.cli", "simulate", "--localizer", localizer,
         "--predictor", predictor, "--seed", "4", "--json"],
        capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    throw = json.loads(result.stdout)["throws"][0]
    assert (throw["localizer"], throw["predictor"]) == (localizer, predictor)
    assert throw["detections_camera"] > 3 and throw["final_intercept_error_m"] is not None
