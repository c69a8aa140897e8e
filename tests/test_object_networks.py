"""The networks retrained for other objects, on throws and frames they never saw.

Segmenters (Piglet's, the tennis ball's, the foam ball's): on fresh frames of the plain
cell (seed 5; they were trained on seed 11) each finds its object as the colour filter
does, where the Piglet-trained one finds neither ball. Predictors: a few throws of the
tennis ball in the padded cup (dataset seed 7, a tuning seed; the shipped tennis-ball
predictors were trained on dataset seed 41), tracked by the colour filter and the radar.
Each predictor answers every prefix of every track; the truth is each throw's drag flight
from its release, checked here against an independent integration with the ball's
published numbers. The Piglet-trained predictors learnt three times the ball's drag and
put the crossing too low; the retrained ones must not. The foam ball's, on a few bare-cup
throws (dataset seed 7): the Piglet-trained ones learnt a third of its drag and answer
high. The bottle's predictors, on a few
fresh bottle throws (dataset seed 7) labelled with their simulated crossings, must have
learnt more than their training mean.
"""

from pathlib import Path

import numpy as np
import pytest

from drake_catch.commands import main
from drake_catch.learning.evaluation import predictor_outputs
from drake_catch.learning.localizer_comparison import ComparisonConfig, compare_localizers
from drake_catch.learning.shards import load_splits, read_manifest
from drake_catch.learning.trajectory_data import prefix_samples
from drake_catch.networks.weights import MODELS_DIR, load_weights
from drake_catch.scenario import PredictorConfig, Scenario
from tests.independent_flight import euler_crossing

pytestmark = pytest.mark.slow  # minutes of simulation: CI's slow stage

SCENARIO = (Path(__file__).resolve().parents[1] / "examples" / "scenarios"
            / "tennis_ball_padded.yaml")
THROWS = 6
# The tennis ball's published numbers (docs/sources.md: ITF 57 g and 6.7 cm, Cd 0.55 from
# Mehta and Pallis), air at 1.2 kg/m^3: k = rho Cd A / (2 m).
TENNIS_K_PER_M = 1.2 * 0.55 * np.pi * 0.0335**2 / (2 * 0.057)
# Each retrained predictor beside the Piglet-trained one of the same design, and what it
# measured on these 6 throws (colour-filter tracks; it was trained on cnn_mask ones): the
# median error of the prefixes 0.2-0.5 s before the crossing, where the arm acts.
PAIRS = {"cnn_predictor_tennis_ball.pt": ("cnn_predictor.pt", 0.020),
         "cnn_predictor_long_tennis_ball.pt": ("cnn_predictor_long.pt", 0.029)}
# The Piglet-trained ones there: 6.3 cm (window 10) and 12.3 cm (window 30).


def _fresh_tracks(folder: Path, scenario: Path, throws: int, thrown: str) -> dict:
    """Every split of a fresh trajectory dataset (dataset seed 7), concatenated."""
    assert main(["dataset", "trajectories", "--out", str(folder), "--throws", str(throws),
                 "--seed", "7", "--scenario", str(scenario), "--quiet"]) == 0
    assert read_manifest(folder)["config"]["object"] == thrown
    parts = list(load_splits(folder, "trajectories").values())
    return {key: np.concatenate([p[key] for p in parts]) for key in parts[0]}


@pytest.fixture(scope="module")
def tennis_tracks(tmp_path_factory):
    return _fresh_tracks(tmp_path_factory.mktemp("tennis_tracks"), SCENARIO, THROWS,
                         "tennis_ball")


def _errors(weights: str, tracks: dict):
    """(X, Y) errors [m] of every prefix, which prefixes end 0.2-0.5 s before the crossing,
    and the prefixes' targets and the predictor's metadata."""
    model, metadata = load_weights(MODELS_DIR / weights, "predictor")
    samples = prefix_samples(tracks["points"], tracks["length"], tracks["intercept_xy_m"],
                             tracks["arrival_time_s"], PredictorConfig().min_points,
                             int(metadata.get("window", 10)))
    errors = predictor_outputs(model, metadata, samples.inputs) - samples.targets
    late = (samples.lead_time_s >= 0.2) & (samples.lead_time_s < 0.5)
    return errors, late, samples.targets, metadata


def _against_piglet_trained(weights: str, piglet_weights: str, tracks: dict,
                            record_property):
    """Both predictors' errors on the same tracks, and their medians 0.2-0.5 s before."""
    retrained, late, _, _ = _errors(weights, tracks)
    piglet, piglet_late, _, _ = _errors(piglet_weights, tracks)
    retrained_m = float(np.median(np.linalg.norm(retrained[late], axis=1)))
    piglet_m = float(np.median(np.linalg.norm(piglet[piglet_late], axis=1)))
    record_property("retrained_median_m", retrained_m)
    record_property("piglet_trained_median_m", piglet_m)
    return retrained, late, piglet, piglet_late, retrained_m, piglet_m


def test_the_tracks_true_crossings_are_the_tennis_balls_drag_flight(tennis_tracks):
    assert len(tennis_tracks["length"]) == THROWS
    for state, xy in zip(tennis_tracks["release_state"], tennis_tracks["intercept_xy_m"]):
        np.testing.assert_allclose(xy, euler_crossing(state, TENNIS_K_PER_M)[0][:2], atol=2e-3)
        # Piglet's drag (three times the ball's) would put the crossing far lower.
        assert euler_crossing(state, 3 * TENNIS_K_PER_M)[0][1] < xy[1] - 0.05


@pytest.mark.parametrize("weights", PAIRS)
def test_a_retrained_predictor_beats_the_piglet_trained_one_on_tennis_balls(
        tennis_tracks, weights, record_property):
    piglet_weights, measured_m = PAIRS[weights]
    retrained, late, piglet, piglet_late, retrained_m, piglet_m = _against_piglet_trained(
        weights, piglet_weights, tennis_tracks, record_property)
    assert late.sum() >= 10 * THROWS
    assert retrained_m <= 1.25 * measured_m
    assert retrained_m < 0.5 * piglet_m
    # Over every prefix too (measured 3.9 and 4.2 cm against 9.8 and 13.2).
    assert (np.median(np.linalg.norm(retrained, axis=1))
            < 0.6 * np.median(np.linalg.norm(piglet, axis=1)))
    # The Piglet-trained one expects three times the drag and answers low (measured: a
    # mean of -4.6 and -12.1 cm in Y); the retrained one's bias is a fraction of that
    # (-1.1 and -2.1 cm).
    piglet_bias_m = float(piglet[piglet_late, 1].mean())
    assert piglet_bias_m < -0.03
    assert abs(float(retrained[late, 1].mean())) < 0.5 * abs(piglet_bias_m)


BOTTLE_SCENARIO = SCENARIO.parent / "bottle_padded.yaml"
BOTTLE_THROWS = 4
# The bottle's retrained predictors and what they measured on these 4 throws (colour
# tracks; trained on cnn_mask ones), 0.2-0.5 s before the crossing, median [m]; their
# training mean, the answer of a predictor that learnt nothing, was 0.198 m off there.
# Over the dataset's 40 test throws they beat the Piglet-trained ones by 3.4 and 5.5 cm
# 300 ms before the crossing
# (examples/results/predictor_cross_evaluation/predictor_cross_evaluation_bottle.md); on
# these 4 the Piglet-trained long window is ahead (8.3 cm), so no ranking is asserted here.
BOTTLE_PREDICTORS = {"cnn_predictor_bottle.pt": 0.140, "cnn_predictor_long_bottle.pt": 0.111}


@pytest.fixture(scope="module")
def bottle_tracks(tmp_path_factory):
    return _fresh_tracks(tmp_path_factory.mktemp("bottle_tracks"), BOTTLE_SCENARIO,
                         BOTTLE_THROWS, "bottle")


@pytest.mark.parametrize("weights", BOTTLE_PREDICTORS)
def test_a_bottle_predictor_learnt_more_than_its_training_mean(bottle_tracks, weights,
                                                               record_property):
    errors, late, targets, metadata = _errors(weights, bottle_tracks)
    median_m = float(np.median(np.linalg.norm(errors[late], axis=1)))
    trivial_m = float(np.median(np.linalg.norm(
        targets[late] - np.asarray(metadata["target_mean"]), axis=1)))
    record_property("median_m", median_m)
    assert late.sum() >= 10 * BOTTLE_THROWS
    assert median_m <= 1.25 * BOTTLE_PREDICTORS[weights]
    assert median_m < 0.8 * trivial_m


FOAM_SCENARIO = SCENARIO.parent / "foam_ball.yaml"
FOAM_THROWS = 6
# The foam ball's published numbers (docs/sources.md: a 7 cm sphere of 35 kg/m^3 foam,
# 6.3 g, Cd 0.5): k = rho Cd A / (2 m), about three times Piglet's.
FOAM_K_PER_M = 1.2 * 0.5 * np.pi * 0.035**2 / (2 * 0.0063)
# The foam ball's retrained predictors beside the Piglet-trained ones of the same design,
# and what they measured on these 6 throws (colour tracks, bare cup; trained on cnn_mask
# tracks of dataset seed 61), 0.2-0.5 s before the crossing, median [m]. The
# Piglet-trained ones there: 17.3 and 36.2 cm.
FOAM_PAIRS = {"cnn_predictor_foam_ball.pt": ("cnn_predictor.pt", 0.038),
              "cnn_predictor_long_foam_ball.pt": ("cnn_predictor_long.pt", 0.033)}


@pytest.fixture(scope="module")
def foam_tracks(tmp_path_factory):
    return _fresh_tracks(tmp_path_factory.mktemp("foam_tracks"), FOAM_SCENARIO, FOAM_THROWS,
                         "foam_ball")


def test_the_foam_balls_true_crossings_are_its_drag_flight(foam_tracks):
    assert len(foam_tracks["length"]) == FOAM_THROWS
    for state, xy in zip(foam_tracks["release_state"], foam_tracks["intercept_xy_m"]):
        np.testing.assert_allclose(xy, euler_crossing(state, FOAM_K_PER_M)[0][:2], atol=2e-3)


@pytest.mark.parametrize("weights", FOAM_PAIRS)
def test_a_foam_ball_predictor_beats_the_piglet_trained_one_on_foam_balls(
        foam_tracks, weights, record_property):
    piglet_weights, measured_m = FOAM_PAIRS[weights]
    retrained, late, piglet, piglet_late, retrained_m, piglet_m = _against_piglet_trained(
        weights, piglet_weights, foam_tracks, record_property)
    assert late.sum() >= 6 * FOAM_THROWS
    assert retrained_m <= 1.25 * measured_m
    assert retrained_m < 0.5 * piglet_m
    # The Piglet-trained one expects a third of the ball's drag and answers high
    # (measured: a mean of +17.7 and +37.4 cm in Y); the retrained one's bias is a
    # fraction of that (-1.4 and -0.1 cm).
    piglet_bias_m = float(piglet[piglet_late, 1].mean())
    assert piglet_bias_m > 0.10
    assert abs(float(retrained[late, 1].mean())) < 0.25 * piglet_bias_m


# Each object's segmenter and what it measured on these 40 frames: own error (through the
# true camera pose, surface moved to the centre), median [m]; the colour filter's there:
# Piglet 1.6 cm, the tennis ball 0.53, the foam ball 0.52. Each found every frame with its
# object (31 and 32 of 40 for the balls).
SEGMENTERS = {"piglet": ("cnn_mask_localizer.pt", 0.017),
              "tennis_ball": ("cnn_mask_localizer_tennis_ball.pt", 0.0055),
              "foam_ball": ("cnn_mask_localizer_foam_ball.pt", 0.0050)}
OTHER_OBJECTS = [name for name in SEGMENTERS if name != "piglet"]


@pytest.mark.parametrize("name", SEGMENTERS)
def test_an_objects_segmenter_finds_it_as_the_colour_filter_does(name, record_property):
    weights, measured_m = SEGMENTERS[name]
    scenario = Scenario.for_object(name)
    scenario.perception.cnn_mask_weights = str(MODELS_DIR / weights)
    report = compare_localizers(scenario, ComparisonConfig(
        localizers=["colour", "cnn_mask"], samples=40, seed=5))
    result = report["results"][0]
    mask, colour = result["localizers"]["cnn_mask"], result["localizers"]["colour"]
    record_property("cnn_mask_own_error_m", mask["own_error"]["median_m"])
    assert result["frames_with_piglet"] >= 25
    assert mask["detection_rate"] >= 0.95 and mask["false_detection_rate"] <= 0.1
    assert mask["own_error"]["median_m"] <= 1.25 * measured_m
    assert mask["own_error"]["median_m"] <= 1.2 * colour["own_error"]["median_m"]


@pytest.mark.parametrize("name", OTHER_OBJECTS)
def test_the_piglet_trained_segmenter_does_not_find_another_object(name):
    report = compare_localizers(Scenario.for_object(name), ComparisonConfig(
        localizers=["cnn_mask"], samples=20, seed=5))
    assert report["results"][0]["frames_with_piglet"] >= 10
    # Measured on 200 fresh frames (seed 31): 0 % of either ball.
    assert report["results"][0]["localizers"]["cnn_mask"]["detection_rate"] <= 0.1


# The paper's localiser retrained for an object (fine-tuned from the Piglet-trained
# weights) and its own error on these 40 frames, median [m]; the Piglet-trained one found
# the foam ball in 3 of its 32 frames, 144 cm off, the tennis ball in 1 of 31, 182 cm, and
# the bottle in all 31, 23.2 cm off (the retrained one: 8.7 cm).
# Last: whether the Piglet-trained one finds the object.
OBJECT_LOCALIZERS = {"foam_ball": ("cnn_localizer_foam_ball.pt", 0.075, False),
                     "tennis_ball": ("cnn_localizer_tennis_ball.pt", 0.088, False),
                     "bottle": ("cnn_localizer_bottle.pt", 0.087, True)}


@pytest.mark.parametrize("name", OBJECT_LOCALIZERS)
def test_the_paper_localiser_retrained_for_an_object_finds_it(name, record_property):
    weights, measured_m, piglet_trained_finds_it = OBJECT_LOCALIZERS[name]
    found = {}
    for chosen in (weights, "cnn_localizer.pt"):
        scenario = Scenario.for_object(name)
        scenario.perception.cnn_weights = str(MODELS_DIR / chosen)
        report = compare_localizers(scenario, ComparisonConfig(
            localizers=["cnn"], samples=40, seed=5))
        assert report["config"]["weights"]["cnn"] == f"models/{chosen}"
        assert report["results"][0]["frames_with_piglet"] >= 25
        found[chosen] = report["results"][0]["localizers"]["cnn"]
    retrained, piglet = found[weights], found["cnn_localizer.pt"]
    record_property("own_error_m", retrained["own_error"]["median_m"])
    assert retrained["detection_rate"] >= 0.95 and retrained["false_detection_rate"] <= 0.1
    assert retrained["own_error"]["median_m"] <= 1.25 * measured_m
    if piglet_trained_finds_it:
        assert piglet["detection_rate"] >= 0.8
        assert retrained["own_error"]["median_m"] < 0.6 * piglet["own_error"]["median_m"]
    else:
        assert piglet["detection_rate"] <= 0.2
