"""ColourFilterLocalizer: the paper's baseline, an OpenCV HSV filter on the colour image.

RGB -> HSV; keep the pixels in Piglet's colour range; back-project those with valid
aligned depth to 3D points; the median on each axis is the location, in the paper frame
through the *believed* camera pose. The detection carries the frame's capture time and a
covariance from the D435 depth model. No pixel in range, or no valid depth, or a broken
image (empty, NaN) gives NoDetection, never a made-up position.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
from pydrake.math import RigidTransform

from drake_catch.contracts import CameraFrame, Detection, NoDetection, OutOfViewFrame, Sensor
from drake_catch.perception.frame_localizer import FrameLocalizer
from drake_catch.scenario import DepthCameraConfig, PerceptionConfig

# The median of N pixel depths is not N times better: neighbouring stereo pixels are
# correlated. We count at most this many as independent.
_MAX_INDEPENDENT_PIXELS = 16
# Lateral uncertainty of the pink blob's median pixel [px].
_LATERAL_STD_PX = 2.0


@dataclass(frozen=True)
class ColourMaskResult:
    mask: np.ndarray  # uint8, 255 where the colour is in range
    points_C: np.ndarray  # (N, 3) in the camera frame, valid depth only


def colour_mask(frame: CameraFrame, perception: PerceptionConfig,
                camera: DepthCameraConfig) -> ColourMaskResult | None:
    """The in-range mask and its back-projected 3D points; None for a broken image."""
    colour, depth = frame.colour, frame.depth_m
    if (colour is None or depth is None or colour.ndim != 3 or colour.shape[2] != 3
            or colour.size == 0 or depth.shape != colour.shape[:2]):
        return None
    hsv = cv2.cvtColor(np.ascontiguousarray(colour, dtype=np.uint8), cv2.COLOR_RGB2HSV)
    mask = cv2.inRange(hsv, np.array(perception.hsv_lower, np.uint8),
                       np.array(perception.hsv_upper, np.uint8))
    return ColourMaskResult(mask=mask, points_C=back_project(mask, depth, camera))


def back_project(mask: np.ndarray, depth_m: np.ndarray, camera: DepthCameraConfig) -> np.ndarray:
    """(N, 3) camera-frame points of the mask's pixels that have valid depth."""
    rows, cols = np.nonzero(mask)
    z = depth_m[rows, cols].astype(float)
    valid = np.isfinite(z) & (z > 0)
    rows, cols, z = rows[valid], cols[valid], z[valid]
    return np.column_stack([(cols - camera.cx_px) * z / camera.focal_px,
                            (rows - camera.cy_px) * z / camera.focal_px, z])


def surface_detection(capture_time_s: float, points_C: np.ndarray, mask: np.ndarray,
                      X_PC_believed: RigidTransform, camera: DepthCameraConfig,
                      sensor: Sensor) -> Detection:
    """The median of a blob's back-projected points, in the paper frame, with its covariance.

    The point lies on the visible surface; `sensor_position_m` lets a filter move it to
    the centre along the line of sight.
    """
    median_C = np.median(points_C, axis=0)
    depth_spread = 1.4826 * float(np.median(np.abs(points_C[:, 2] - median_C[2])))
    covariance = surface_covariance(X_PC_believed, camera, float(median_C[2]), len(points_C),
                                    depth_spread, touches_border(mask))
    return Detection(capture_time_s=capture_time_s,
                     position_m=tuple(float(v) for v in X_PC_believed @ median_C),
                     sensor=sensor, covariance_m2=covariance,
                     sensor_position_m=tuple(float(v) for v in X_PC_believed.translation()))


def surface_covariance(X_PC: RigidTransform, camera: DepthCameraConfig, depth_m: float,
                       pixels: int, depth_spread_m: float, at_border: bool
                       ) -> tuple[float, ...]:
    """A blob's uncertainty in the paper frame, for filters that use one (not the paper's).

    Depth: the D435 RMS error of the median, the toy's radius (the visible surface lies
    in front of its centre), and the robust spread of the blob's depths, which grows when
    motion blur smears the toy over the background. A blob cut by the image border has a
    biased median: five times the standard deviation.
    """
    n = min(pixels, _MAX_INDEPENDENT_PIXELS)
    lateral = _LATERAL_STD_PX * depth_m / camera.focal_px + 0.01
    axial = float(camera.depth_rms_m(np.array(depth_m))) / np.sqrt(n)
    axial = float(np.sqrt(axial**2 + 0.03**2 + depth_spread_m**2))
    if at_border:
        lateral, axial = 5 * lateral, 5 * axial
    R = X_PC.rotation().matrix()
    covariance = R @ np.diag([lateral**2, lateral**2, axial**2]) @ R.T
    return tuple(float(v) for v in covariance.ravel())


def touches_border(mask: np.ndarray, margin_px: int = 2) -> bool:
    """Whether the blob reaches the image border (so part of it is cut off)."""
    return bool(mask[:margin_px].any() or mask[-margin_px:].any()
                or mask[:, :margin_px].any() or mask[:, -margin_px:].any())


class ColourFilterLocalizer(FrameLocalizer):
    """Input `frame` (CameraFrame | OutOfViewFrame | NoFrame); output `detection`."""

    def __init__(self, perception: PerceptionConfig, camera: DepthCameraConfig,
                 X_PC_believed: RigidTransform, min_pixels: int = 3,
                 sensor: Sensor = Sensor.CAMERA):
        super().__init__(sensor)
        self._perception = perception
        self._camera = camera
        self._X_PC = X_PC_believed
        self._min_pixels = min_pixels

    def locate(self, frame) -> Detection | NoDetection:
        """The paper's colour-filter localisation of one frame."""
        return self.locate_with_mask(frame)[0]

    def locate_with_mask(self, frame) -> tuple[Detection | NoDetection,
                                               ColourMaskResult | None]:
        """The localisation and the mask it came from (None for a broken image)."""
        if isinstance(frame, OutOfViewFrame):
            # No pixel could show Piglet, so none is in its colour range.
            return NoDetection(frame.capture_time_s, self.sensor, "Piglet out of view"), None
        if not isinstance(frame, CameraFrame):
            return NoDetection(0.0, self.sensor, "no frame"), None
        result = colour_mask(frame, self._perception, self._camera)
        if result is None:
            return NoDetection(frame.capture_time_s, self.sensor, "unusable image"), None
        if len(result.points_C) < self._min_pixels:
            reason = "no pixel in range" if not result.mask.any() else "no valid depth"
            return NoDetection(frame.capture_time_s, self.sensor, reason), result
        detection = surface_detection(frame.capture_time_s, result.points_C, result.mask,
                                      self._X_PC, self._camera, self.sensor)
        return detection, result

    def project(self, position_P) -> tuple[float, float]:
        """Pixel (u, v) where a paper-frame point appears, through the believed pose."""
        x, y, z = self._X_PC.inverse() @ np.asarray(position_P, dtype=float)
        c = self._camera
        return c.focal_px * x / z + c.cx_px, c.focal_px * y / z + c.cy_px
