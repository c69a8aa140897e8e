"""Test metrics of the two networks next to the paper's baselines, on the same data.

Localiser: 3D error in the paper frame against ground truth, the CNN's output taken
through the believed camera pose exactly as the colour filter's is, on the frames where
Piglet is in view; presence accuracy; and the trivial baseline (always the training
mean position). Predictor: intercept error of the CNN, of the paper's ballistic
least-squares fit over the whole prefix, and of the trivial baseline (the training
mean crossing), on the same test prefixes.
"""

from __future__ import annotations

import numpy as np
import torch
from pydrake.math import RigidTransform

from drake_catch.learning.trajectory_data import PrefixSamples
from drake_catch.networks.preprocess import network_input
from drake_catch.networks.track_features import array_to_track, normalise_windows
from drake_catch.prediction.ballistic import ballistic_intercept


def _median(values) -> float | None:
    values = np.asarray(values, float)
    return float(np.median(values)) if len(values) else None


def _share(flags) -> float | None:
    return float(np.mean(flags)) if len(flags) else None


def _p95(values) -> float | None:
    values = np.asarray(values, float)
    return float(np.percentile(values, 95)) if len(values) else None


@torch.no_grad()
def localizer_outputs(model: torch.nn.Module, metadata: dict, colour: np.ndarray,
                      depth_mm: np.ndarray, batch: int = 64) -> tuple[np.ndarray, np.ndarray]:
    """(camera-frame positions (N, 3) [m], presence probabilities (N,)) for stored frames."""
    mean = np.asarray(metadata["target_mean"], np.float32)
    std = np.asarray(metadata["target_std"], np.float32)
    positions, presence = [], []
    for start in range(0, len(colour), batch):
        x = torch.from_numpy(network_input(colour[start:start + batch],
                                           depth_mm[start:start + batch]))
        out = model(x).numpy()
        positions.append(out[:, :3] * std + mean)
        presence.append(1.0 / (1.0 + np.exp(-out[:, 3])))
    return np.concatenate(positions), np.concatenate(presence)


def localizer_metrics(model, metadata: dict, test: dict[str, np.ndarray],
                      X_PC_believed: RigidTransform, train_mean_C: np.ndarray) -> dict:
    """The CNN next to the colour filter and the trivial baseline on the same frames."""
    positions_C, presence = localizer_outputs(model, metadata, test["colour"], test["depth_mm"])
    says_present = presence >= 0.5
    truth_present = test["truth_present"].astype(bool)
    truth = test["truth_P"].astype(float)
    cnn_P = np.array([X_PC_believed @ p for p in positions_C.astype(float)]).reshape(-1, 3)
    colour_P = test["colour_filter_P"].astype(float)
    colour_found = np.isfinite(colour_P).all(axis=1)
    trivial_P = X_PC_believed @ np.asarray(train_mean_C, float)
    cnn_error = np.linalg.norm(cnn_P - truth, axis=1)
    colour_error = np.linalg.norm(np.where(colour_found[:, None], colour_P, 0.0) - truth, axis=1)
    trivial_error = np.linalg.norm(trivial_P[None, :] - truth, axis=1)
    both = truth_present & says_present & colour_found
    return {
        "frames": int(len(truth)), "frames_with_piglet": int(truth_present.sum()),
        "presence_accuracy": float(np.mean(says_present == truth_present)),
        "cnn_detection_rate": float(says_present[truth_present].mean()) if truth_present.any()
        else None,
        "cnn_false_detection_rate": float(says_present[~truth_present].mean())
        if (~truth_present).any() else None,
        "colour_filter_detection_rate": float(colour_found[truth_present].mean())
        if truth_present.any() else None,
        "cnn_median_error_m": _median(cnn_error[truth_present & says_present]),
        "cnn_p95_error_m": _p95(cnn_error[truth_present & says_present]),
        "colour_filter_median_error_m": _median(colour_error[truth_present & colour_found]),
        "colour_filter_p95_error_m": _p95(colour_error[truth_present & colour_found]),
        # Gross errors: a detection this far off is another object's (or the background's).
        "cnn_over_20cm": _share(cnn_error[truth_present & says_present] > 0.2),
        "colour_filter_over_20cm": _share(colour_error[truth_present & colour_found] > 0.2),
        "trivial_median_error_m": _median(trivial_error[truth_present]),
        "frames_both_detect": int(both.sum()),
        "cnn_median_error_both_m": _median(cnn_error[both]),
        "colour_filter_median_error_both_m": _median(colour_error[both]),
    }


@torch.no_grad()
def predictor_outputs(model: torch.nn.Module, metadata: dict, inputs: np.ndarray) -> np.ndarray:
    """Crossings (N, 2) [m] for raw windows (N, size, 5), as `prefix_samples` makes them."""
    mean = np.asarray(metadata["target_mean"], np.float32)
    std = np.asarray(metadata["target_std"], np.float32)
    if "input_mean" in metadata:
        inputs = normalise_windows(inputs, metadata["input_mean"], metadata["input_std"])
    return model(torch.from_numpy(inputs)).numpy() * std + mean


def ballistic_predictions(points: np.ndarray, samples: PrefixSamples) -> np.ndarray:
    """The paper's fit over each whole prefix; NaN where it gives no crossing."""
    out = np.full((len(samples.targets), 2), np.nan)
    for k, (i, n) in enumerate(zip(samples.track_index, samples.prefix_length)):
        result = ballistic_intercept(array_to_track(points[i, :n]))
        if result is not None:
            out[k] = result[0]
    return out


def predictor_metrics(model, metadata: dict, points: np.ndarray, samples: PrefixSamples,
                      train_mean_xy: np.ndarray, lead_s: float = 0.3) -> dict:
    """CNN, ballistic fit and trivial baseline on the same prefixes (all, and >= lead_s)."""
    cnn = predictor_outputs(model, metadata, samples.inputs)
    ballistic = ballistic_predictions(points, samples)
    target = samples.targets.astype(float)
    cnn_error = np.linalg.norm(cnn - target, axis=1)
    ballistic_error = np.linalg.norm(ballistic - target, axis=1)
    trivial_error = np.linalg.norm(np.asarray(train_mean_xy)[None, :] - target, axis=1)
    answered = np.isfinite(ballistic_error)
    # The prefix of each track closest to `lead_s` before the crossing (not after).
    early = np.zeros(len(target), bool)
    for track in np.unique(samples.track_index):
        rows = np.nonzero((samples.track_index == track) & (samples.lead_time_s >= lead_s))[0]
        if len(rows):
            early[rows[np.argmin(samples.lead_time_s[rows])]] = True
    final = np.zeros(len(target), bool)
    for track in np.unique(samples.track_index):
        rows = np.nonzero(samples.track_index == track)[0]
        final[rows[np.argmax(samples.prefix_length[rows])]] = True
    return {
        "tracks": int(len(np.unique(samples.track_index))), "prefixes": int(len(target)),
        "cnn_median_error_m": _median(cnn_error),
        "ballistic_median_error_m": _median(ballistic_error[answered]),
        "ballistic_answered_fraction": float(answered.mean()) if len(answered) else None,
        "cnn_median_error_where_ballistic_answers_m": _median(cnn_error[answered]),
        "trivial_median_error_m": _median(trivial_error),
        f"cnn_median_error_{int(lead_s * 1000)}ms_before_m": _median(cnn_error[early]),
        f"ballistic_median_error_{int(lead_s * 1000)}ms_before_m":
            _median(ballistic_error[early & answered]),
        "cnn_median_error_last_prefix_m": _median(cnn_error[final]),
        "ballistic_median_error_last_prefix_m": _median(ballistic_error[final & answered]),
    }
