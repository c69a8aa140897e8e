"""The paper's learned predictor: a small CNN from the last ten track points to (X, Y).

`predictor.cnn_window` gives the network a longer window (ours; its weights must be
trained for it); the paper's is ten points.

The network answers only where Piglet crosses the plane Z = -0.4 m, as in the paper.
The estimate's arrival time, which our controller contract also carries, comes from a
straight-line fit of Z over the same ten points (Z is nearly linear in time over the
last few tenths of a second; drag slows it by a few per cent).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from drake_catch.contracts import Track
from drake_catch.frames import INTERCEPTION_PLANE_Z_M
from drake_catch.networks.track_features import (
    FEATURES,
    WINDOW,
    normalise_windows,
    track_to_array,
    window_features,
)
from drake_catch.networks.weights import load_weights, weights_path
from drake_catch.prediction.track_predictor import TrackPredictor
from drake_catch.scenario import PredictorConfig


def predictor_weights_path(config: PredictorConfig) -> Path:
    return weights_path(config.cnn_weights, "predictor")


def arrival_time_from_window(points: np.ndarray) -> float | None:
    """When a straight-line fit of Z(t) over the last ten points reaches the plane."""
    last = points[-WINDOW:]
    if len(last) < 2 or np.ptp(last[:, 0]) <= 0:
        return None
    slope, intercept = np.polyfit(last[:, 0], last[:, 3], 1)
    if slope >= 0:
        return None  # not coming toward the robot
    return float((INTERCEPTION_PLANE_Z_M - intercept) / slope)


class CnnEstimator:
    """Track -> ((X, Y), arrival time) with the CNN, or None."""

    def __init__(self, config: PredictorConfig):
        self._window = config.cnn_window
        self._model, metadata = load_weights(predictor_weights_path(config), "predictor",
                                             [self._window, FEATURES])
        self._input_normalisation = ((metadata["input_mean"], metadata["input_std"])
                                     if "input_mean" in metadata else None)
        self._mean = np.asarray(metadata["target_mean"], np.float32)
        self._std = np.asarray(metadata["target_std"], np.float32)
        # A process-wide torch setting: set once here, not on every estimate.
        torch.set_num_threads(config.cnn_threads)

    def point(self, points: np.ndarray) -> np.ndarray:
        """The network's (X, Y) for a track's points (n, 5: t, X, Y, Z, flag)."""
        window = window_features(points, self._window)[None]
        if self._input_normalisation is not None:
            window = normalise_windows(window, *self._input_normalisation)
        x = torch.from_numpy(window)
        with torch.inference_mode():
            return self._model(x)[0].numpy() * self._std + self._mean

    def __call__(self, track: Track):
        points = track_to_array(track)
        arrival = arrival_time_from_window(points)
        if arrival is None:
            return None
        xy = self.point(points)
        return (float(xy[0]), float(xy[1])), arrival


def make_cnn_predictor(config: PredictorConfig) -> TrackPredictor:
    """The paper's CNN predictor on the common `track` -> `intercept` ports."""
    return TrackPredictor("cnn", config, CnnEstimator(config))


def build_cnn_predictor(context) -> TrackPredictor:
    """The registry's factory (drake_catch.registry)."""
    return make_cnn_predictor(context.scenario.predictor)


def offline_cnn(drag_per_m: float, min_points: int) -> CnnEstimator:
    """The registry's offline estimator: the shipped network on a track."""
    return CnnEstimator(PredictorConfig(name="cnn"))
