"""The CNN predictor's input: a track as an array, and its last points as a window.

Each point is (capture time, X, Y, Z, sensor flag: camera 1, radar 0) in the paper
frame; the network sees the last `window` (the paper's ten) as (X, Y, Z, time since the
window's first point, flag), zero-padded at the front when fewer exist. The loop and the dataset
code build windows with these same functions.
"""

from __future__ import annotations

import numpy as np

from drake_catch.contracts import CAMERA_SENSORS, Detection, Sensor, Track

WINDOW = 10
FEATURES = 5  # X, Y, Z, time since the window's first point, sensor flag


def track_to_array(track: Track) -> np.ndarray:
    """(n, 5): capture time, X, Y, Z, sensor flag (camera 1, radar 0)."""
    return np.array([(d.capture_time_s, *d.position_m, 1.0 if d.sensor in CAMERA_SENSORS else 0.0)
                     for d in track.detections], dtype=np.float64).reshape(-1, 5)


def array_to_track(points: np.ndarray) -> Track:
    """The Track of an (n, 5) array, as track_to_array wrote it."""
    return Track(tuple(Detection(float(t), (float(x), float(y), float(z)),
                                 Sensor.CAMERA if flag > 0.5 else Sensor.RADAR)
                       for t, x, y, z, flag in points))


def window_features(points: np.ndarray, size: int = WINDOW) -> np.ndarray:
    """The network's (size, 5) input from a track's points (n, 5: t, X, Y, Z, flag)."""
    last = points[-size:]
    window = np.zeros((size, FEATURES), np.float32)
    if len(last):
        window[size - len(last):, :3] = last[:, 1:4]
        window[size - len(last):, 3] = last[:, 0] - last[0, 0]
        window[size - len(last):, 4] = last[:, 4]
    return window


def normalise_windows(windows: np.ndarray, mean, std) -> np.ndarray:
    """Windows (..., size, 5) with each point's features standardised; padding stays 0.

    Ours, for predictors trained with input normalisation (their weights file carries
    `input_mean` and `input_std`); the paper's network sees raw metres and seconds.
    """
    windows = np.asarray(windows, np.float32)
    padding = (windows == 0).all(axis=-1, keepdims=True)
    scaled = (windows - np.asarray(mean, np.float32)) / np.asarray(std, np.float32)
    return np.where(padding, 0.0, scaled).astype(np.float32)


def input_statistics(windows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per-feature mean and spread over the points (not the padding) of training windows."""
    points = windows.reshape(-1, windows.shape[-1])
    points = points[~(points == 0).all(axis=1)]
    return points.mean(axis=0), np.maximum(points.std(axis=0), 1e-3)
