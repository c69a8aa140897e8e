"""CnnMaskLocalizer (ours): a CNN finds Piglet's pixels; its depth is read, not guessed.

The paper's CNN regresses (x, y, z) from a 120x160 image, and most of its error is depth.
This localiser asks the network only where Piglet is: SegmenterNet marks Piglet's pixels
at the network's resolution (the same resized input as the paper's CNN); the strongest
blob's probabilities are upsampled to the camera's resolution and its pixels
back-projected with the full-resolution depth image, as the colour filter does with its
HSV mask. A front-cluster gate keeps the blob's depths from mixing with the background
behind it where the upsampled edge overlaps it. The answer is the median visible-surface
point, with the colour filter's covariance model, so filters treat it alike.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import torch
from pydrake.math import RigidTransform

from drake_catch.contracts import CameraFrame, Detection, NoDetection, OutOfViewFrame, Sensor
from drake_catch.networks.preprocess import network_input, resize_frame
from drake_catch.networks.weights import check_camera, load_weights, weights_path
from drake_catch.perception.colour_filter import back_project, surface_detection
from drake_catch.perception.frame_localizer import FrameLocalizer, unusable_frame
from drake_catch.scenario import DepthCameraConfig, PerceptionConfig

# Depths more than this plus three D435 RMS errors behind the blob's front belong to
# the background (Piglet is about 0.15 m deep).
_FRONT_GATE_M = 0.15
_FRONT_QUANTILE = 30


def mask_weights_path(perception: PerceptionConfig) -> Path:
    return weights_path(perception.cnn_mask_weights, "segmenter")


def strongest_blob(probability: np.ndarray, threshold: float) -> np.ndarray | None:
    """The connected region above `threshold` with the most probability, as a bool mask."""
    above = (probability >= threshold).astype(np.uint8)
    count, labels = cv2.connectedComponents(above, connectivity=8)
    if count < 2:
        return None
    mass = np.bincount(labels.ravel(), weights=probability.ravel(), minlength=count)
    mass[0] = 0.0
    return labels == int(np.argmax(mass))


def front_cluster(points_C: np.ndarray, camera: DepthCameraConfig) -> np.ndarray:
    """The points whose depth lies near the blob's front (drops background behind it)."""
    z = points_C[:, 2]
    front = float(np.percentile(z, _FRONT_QUANTILE))
    gate = _FRONT_GATE_M + 3.0 * float(camera.depth_rms_m(np.array(front)))
    return points_C[np.abs(z - front) <= gate]


class CnnMaskLocalizer(FrameLocalizer):
    """Input `frame` (CameraFrame | OutOfViewFrame | NoFrame); output `detection`."""

    def __init__(self, perception: PerceptionConfig, camera: DepthCameraConfig,
                 X_PC_believed: RigidTransform, min_pixels: int = 3):
        super().__init__()
        path = mask_weights_path(perception)
        self._shape = [4, perception.cnn_input_height, perception.cnn_input_width]
        self._model, metadata = load_weights(path, "segmenter", self._shape)
        check_camera(path, metadata, camera)
        self._camera = camera
        self._threshold = perception.cnn_mask_threshold
        self._min_pixels = min_pixels
        # A process-wide torch setting: set once here, not on every frame.
        torch.set_num_threads(perception.cnn_threads)
        self._X_PC = X_PC_believed

    def probability(self, frame: CameraFrame) -> np.ndarray:
        """(h, w) probability that each network pixel shows Piglet."""
        colour, depth_mm = resize_frame(frame.colour, frame.depth_m, self._shape[1],
                                        self._shape[2])
        x = torch.from_numpy(network_input(colour, depth_mm)[None])
        with torch.inference_mode():
            return torch.sigmoid(self._model(x))[0, 0].numpy()

    def full_resolution_mask(self, probability: np.ndarray) -> np.ndarray | None:
        """The strongest blob at the camera's resolution, or None without one."""
        blob = strongest_blob(probability, self._threshold)
        if blob is None:
            return None
        size = (self._camera.width, self._camera.height)
        smooth = cv2.resize(np.where(blob, probability, 0.0).astype(np.float32), size,
                            interpolation=cv2.INTER_LINEAR)
        return smooth >= self._threshold

    def locate(self, frame) -> Detection | NoDetection:
        if isinstance(frame, OutOfViewFrame):
            return NoDetection(frame.capture_time_s, Sensor.CAMERA, "Piglet out of view")
        refusal = unusable_frame(frame)
        if refusal is not None:
            return refusal
        probability = self.probability(frame)
        mask = self.full_resolution_mask(probability)
        if mask is None:
            return NoDetection(frame.capture_time_s, Sensor.CAMERA,
                               f"cnn_mask: no Piglet (peak {probability.max():.2f})")
        points = back_project(mask, frame.depth_m, self._camera)
        if len(points) >= self._min_pixels:
            points = front_cluster(points, self._camera)
        if len(points) < self._min_pixels:
            return NoDetection(frame.capture_time_s, Sensor.CAMERA, "no valid depth")
        return surface_detection(frame.capture_time_s, points, mask, self._X_PC,
                                 self._camera, Sensor.CAMERA)
