"""CnnLocalizer: the paper's learned localiser, a VGG16-style CNN on the RGB-D frame.

The frame is resized to the network's input (drake_catch.networks.preprocess, the same
code that made its training data); the network answers Piglet's position in the
camera frame and whether it is in view. The position goes to the paper frame through
the *believed* camera pose, as the colour filter's does, and carries the covariance
the network's residuals had on its validation set. A frame in which the presence
output is below the threshold gives NoDetection. Inference runs without gradients on
a bounded number of torch threads.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
from pydrake.math import RigidTransform

from drake_catch.contracts import CameraFrame, Detection, NoDetection, Sensor
from drake_catch.networks.preprocess import network_input, resize_frame
from drake_catch.networks.weights import check_camera, load_weights, weights_path
from drake_catch.perception.frame_localizer import FrameLocalizer, unusable_frame
from drake_catch.scenario import DepthCameraConfig, PerceptionConfig


def localizer_weights_path(perception: PerceptionConfig) -> Path:
    return weights_path(perception.cnn_weights, "localizer")


class CnnLocalizer(FrameLocalizer):
    """Input `frame` (CameraFrame | NoFrame); output `detection` (Detection | NoDetection).

    It sees every frame (the camera renders frames without Piglet for it too): telling
    whether Piglet is there is part of its job.
    """

    def __init__(self, perception: PerceptionConfig, camera: DepthCameraConfig,
                 X_PC_believed: RigidTransform):
        super().__init__()
        path = localizer_weights_path(perception)
        self._shape = [4, perception.cnn_input_height, perception.cnn_input_width]
        self._model, metadata = load_weights(path, "localizer", self._shape)
        check_camera(path, metadata, camera)
        self._mean = np.asarray(metadata["target_mean"], np.float32)
        self._std = np.asarray(metadata["target_std"], np.float32)
        covariance_C = np.asarray(metadata.get("residual_covariance_C", np.eye(3) * 0.01))
        R = X_PC_believed.rotation().matrix()
        self._covariance_P = tuple(float(v) for v in (R @ covariance_C @ R.T).ravel())
        self._threshold = perception.cnn_presence_threshold
        # A process-wide torch setting: set once here, not on every frame.
        torch.set_num_threads(perception.cnn_threads)
        self._X_PC = X_PC_believed

    def network_answer(self, frame: CameraFrame) -> tuple[np.ndarray, float]:
        """(position in the camera frame [m], presence probability) for one frame."""
        colour, depth_mm = resize_frame(frame.colour, frame.depth_m, self._shape[1],
                                        self._shape[2])
        x = torch.from_numpy(network_input(colour, depth_mm)[None])
        with torch.inference_mode():
            out = self._model(x)[0].numpy()
        return out[:3] * self._std + self._mean, float(1.0 / (1.0 + np.exp(-out[3])))

    def locate(self, frame) -> Detection | NoDetection:
        refusal = unusable_frame(frame)
        if refusal is not None:
            return refusal
        p_C, presence = self.network_answer(frame)
        if presence < self._threshold:
            return NoDetection(frame.capture_time_s, Sensor.CAMERA,
                               f"cnn: no Piglet (presence {presence:.2f})")
        p_P = self._X_PC @ p_C.astype(float)
        return Detection(capture_time_s=frame.capture_time_s,
                         position_m=tuple(float(v) for v in p_P), sensor=Sensor.CAMERA,
                         covariance_m2=self._covariance_P)
