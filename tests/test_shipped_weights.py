"""The shipped CNN weights on data they were not trained on, next to the paper's baselines.

Localiser: a freshly rendered set (dataset seed 11; training used seed 1, so these are
new throws in new lab conditions). Predictor: the session's 20 simulated throws with
both sensors (cell seeds 0-19; training used dataset seed 1). The numbers are printed
(pytest -s) and written to the test report.
"""

import numpy as np
import pytest
from pydrake.math import RigidTransform

from drake_catch.commands import main
from drake_catch.frames import INTERCEPTION_PLANE_Z_M
from drake_catch.learning.evaluation import localizer_metrics, predictor_metrics
from drake_catch.learning.shards import load_split, read_manifest
from drake_catch.learning.trajectory_data import MAX_POINTS, prefix_samples
from drake_catch.networks.track_features import track_to_array
from drake_catch.networks.weights import DEFAULT_WEIGHTS, load_weights
from drake_catch.world.aerodynamics import propagate_to_plane

pytestmark = pytest.mark.slow  # minutes of simulation: CI's slow stage


@pytest.fixture(scope="module")
def fresh_frames(tmp_path_factory):
    folder = tmp_path_factory.mktemp("fresh_frames")
    assert main(["dataset", "localization", "--out", str(folder), "--samples", "80",
                 "--seed", "11", "--quiet"]) == 0
    parts = [load_split(folder, split, "localization") for split in ("train", "validation",
                                                                     "test")]
    frames = {key: np.concatenate([p[key] for p in parts]) for key in parts[0]}
    return frames, read_manifest(folder)


def test_cnn_localiser_next_to_the_colour_filter(fresh_frames, record_property):
    frames, manifest = fresh_frames
    model, metadata = load_weights(DEFAULT_WEIGHTS["localizer"], "localizer", [4, 120, 160])
    metrics = localizer_metrics(model, metadata, frames,
                                RigidTransform(np.array(manifest["config"]["X_PC_believed"])),
                                np.asarray(metadata["target_mean"]))
    for key, value in metrics.items():
        record_property(key, value)
    print("\nCNN localiser on fresh frames:", metrics)
    # Measured with 0.11.0's weights on these 80 frames (62 with Piglet in view): the CNN
    # 11.6 cm, the colour filter 7.2 cm and 95 % of the frames, the training mean 102 cm,
    # Piglet's presence right in all 80; a quarter more error (or less found) fails.
    assert metrics["frames_with_piglet"] >= 0.75 * 62
    assert metrics["cnn_median_error_m"] <= 1.25 * 0.116
    assert metrics["presence_accuracy"] >= 0.95
    assert metrics["colour_filter_median_error_m"] <= 1.25 * 0.072
    assert metrics["colour_filter_detection_rate"] >= 0.75 * 0.95
    assert metrics["trivial_median_error_m"] >= 0.75 * 1.02


@pytest.fixture(scope="module")
def session_prefixes(ekf_runs):
    cell, runs = ekf_runs
    points = np.zeros((len(runs), MAX_POINTS, 5))
    lengths, xy, arrivals = [], [], []
    for i, (throw, _outcome, _frames, _picks, track) in enumerate(runs):
        array = track_to_array(track)[:MAX_POINTS]
        points[i, :len(array)] = array
        crossing = propagate_to_plane(throw.position_m, throw.velocity_m_s,
                                      cell.drag_constant_per_m, INTERCEPTION_PLANE_Z_M)
        lengths.append(len(array))
        xy.append(crossing.position_m[:2])
        arrivals.append(crossing.time_to_cross_s)
    samples = prefix_samples(points, np.array(lengths), np.array(xy), np.array(arrivals),
                             cell.scenario.predictor.min_points)
    return points, samples


def test_cnn_predictor_beats_the_ballistic_fit(session_prefixes, record_property):
    points, samples = session_prefixes
    model, metadata = load_weights(DEFAULT_WEIGHTS["predictor"], "predictor", [10, 5])
    metrics = predictor_metrics(model, metadata, points, samples,
                                np.asarray(metadata["target_mean"]))
    for key, value in metrics.items():
        record_property(key, value)
    print("\nCNN predictor on the session's tracks:", metrics)
    assert metrics["tracks"] == 20
    # Measured on these 768 prefixes: the CNN 6.9 cm (6.3 cm 300 ms before the crossing),
    # the ballistic fit 68.6 cm (35.3 cm), the training mean 10.9 cm: the README's 6.9 cm.
    assert metrics["cnn_median_error_m"] <= 1.25 * 0.069
    assert metrics["cnn_median_error_300ms_before_m"] <= 1.25 * 0.063
    assert metrics["cnn_median_error_m"] < metrics["trivial_median_error_m"]
    # The paper's finding: the CNN predicts better than the ballistic fit.
    assert (metrics["cnn_median_error_where_ballistic_answers_m"]
            < metrics["ballistic_median_error_m"])
    assert (metrics["cnn_median_error_300ms_before_m"]
            < metrics["ballistic_median_error_300ms_before_m"])


# The cnn_mask localiser's segmenters, Piglet's among them: tests/test_object_networks.py.
