"""The learned pipeline in the closed loop, and every localiser x predictor from the CLI."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from drake_catch.cell import build_cell
from drake_catch.experiments.pipelines import apply_pipeline
from drake_catch.scenario import load_scenario
from tests.simulation import simulate_seed, without_robot_safety

pytestmark = pytest.mark.slow  # minutes of simulation: CI's slow stage

CNN_SEEDS = range(10)
# Measured on CNN_SEEDS (tuning block): catches, and the median final-estimate error
# [m]. Each test asserts at most two catches fewer and at most a quarter more error.
# These seeds are not the README's throws; its rates are the held-out reports under
# examples/results/. cnn+cnn with the paper's localiser as retrained in 0.11.0: 8
# catches, 0.0797 m (the earlier weights: 6, 0.0927 m). Left to the CLI test below and
# the held-out reports, for two to three minutes of the suite each: cnn+ballistic (1
# catch, 0.3431 m: only its error bound could fail here), colour+cnn (0.5.0: 6, 0.0655 m;
# its predictor runs in cnn+cnn here) and cnn_mask+cnn (0.10.0: 9, 0.0654 m; its
# localiser runs with the long predictor here).
MEASURED = {"cnn+cnn": (8, 0.0797)}


# Ours with the long-window predictor trained on cnn_mask tracks (0.10.0): 10, 0.0480 m.
LONG_PREDICTOR = Path(__file__).parents[1] / "examples/scenarios/cnn_mask_long_predictor.yaml"
# The paper's two networks with our long-window predictor trained on the colour filter's
# and the paper's CNN localiser's tracks together (0.13.0): 9 catches, 0.0498 m (trained
# on the CNN localiser's tracks alone: 9, 0.0467 m; the paper's predictor trained on them,
# 0.12.0: 5, 0.0817 m, left to the held-out report and the shipped-files test).
MIX_PREDICTOR = LONG_PREDICTOR.with_name("mix_long_predictor.yaml")
SCENARIOS = {"cnn_mask+cnn, long predictor": (LONG_PREDICTOR, "cnn_mask+cnn"),
             "cnn+cnn, long predictor on the mix": (MIX_PREDICTOR, "cnn+cnn")}
MEASURED["cnn_mask+cnn, long predictor"] = (10, 0.0480)
MEASURED["cnn+cnn, long predictor on the mix"] = (9, 0.0498)


@pytest.mark.parametrize("pipeline", sorted(MEASURED))
def test_the_learned_pipelines_catch_near_their_measured_rate(pipeline, record_property):
    path, name = SCENARIOS.get(pipeline, (None, pipeline))
    scenario = apply_pipeline(without_robot_safety(load_scenario(path)), name)
    cell = build_cell(scenario)
    results = [simulate_seed(cell, seed) for seed in CNN_SEEDS]
    caught = sum(result.outcome.caught for result in results)
    record_property("caught", f"{caught}/{len(results)}")
    print(f"\n{pipeline} caught {caught}/{len(results)}:",
          [(r.outcome.outcome, r.perception.detections_camera) for r in results])
    assert all(result.perception.detections_camera > 3 for result in results)
    measured_caught, measured_error_m = MEASURED[pipeline]
    assert caught >= measured_caught - 2
    errors = [r.perception.final_intercept_error_m for r in results]
    assert None not in errors
    assert np.median(errors) <= 1.25 * measured_error_m


# Seed 4 from the CLI, measured at the 0.13.0 work: camera detections and the final
# estimate's distance from the true crossing [m].
CLI_SEED_4 = {("colour", "ballistic"): (18, 0.159), ("colour", "cnn"): (18, 0.093),
              ("cnn", "ballistic"): (18, 0.155), ("cnn", "cnn"): (18, 0.124),
              ("cnn_mask", "ekf"): (18, 0.049)}


@pytest.mark.parametrize("localizer, predictor", list(CLI_SEED_4))
def test_every_localiser_and_predictor_pair_runs_from_the_cli(localizer, predictor):
    result = subprocess.run(
        [sys.executable, "-m", "drake_catch", "simulate", "--localizer", localizer,
         "--predictor", predictor, "--seed", "4", "--json"],
        capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    throw = json.loads(result.stdout)["throws"][0]
    assert (throw["localizer"], throw["predictor"]) == (localizer, predictor)
    detections, error_m = CLI_SEED_4[(localizer, predictor)]
    assert throw["detections_camera"] >= 0.75 * detections
    assert throw["final_intercept_error_m"] <= 1.25 * error_m
