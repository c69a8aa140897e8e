"""CameraModel: the D435's imperfections on top of RgbdSensor's ideal render.

Its parameters (DepthCameraConfig) come from Intel's datasheet and depth-quality white
paper (docs/sources.md, "Intel RealSense D435").

At each frame (default 30 fps) it captures the rendered colour, depth and label images
and applies, each switchable in DepthCameraConfig:
- motion blur: Piglet's image-plane velocity (from its true motion) times the colour
  exposure gives a line kernel; Piglet is smeared over the background behind it
  (inpainted), I = K * (M I) + (1 - K * M) B. Where the depth imagers' shorter
  exposure smears it partially, stereo matching fails and depth is invalid;
- invalid depth (0) outside 0.11-10 m and where the scene's depth jumps (object
  edges);
- colour and depth out of step (off by default): the colour module's rolling shutter
  exposes row r at `colour_depth_offset_s + r / height * rolling_shutter_readout_s`
  after the (global-shutter) depth capture, so a moving Piglet's colour image lies
  where it was then, over the background's depth. The shift uses Piglet's mean row;
  the shear within it (under 4 ms of readout across its rows) is left out;
- depth noise: Gaussian with the D435 RMS model sigma = z^2 * subpixel / (f * B);
- colour noise: Gaussian, in 8-bit levels;
- capture latency: a frame becomes available `capture_latency_s` after capture.
Every draw comes from the throw's seed and the frame number. The per-pixel noise fields
come from OpenCV's generator seeded from that draw: a full frame of normals costs a
third of what numpy's takes, and the noise is a third of the camera model's time.

A localiser that looks only for Piglet (the colour filter) learns nothing from a frame in
which Piglet cannot be in view, so unless `render_every_frame` is set such a frame is
neither rendered nor processed: it is delivered as an `OutOfViewFrame`. "Cannot be in
view" is geometry: Piglet's bounding sphere, grown by how far it moves in one exposure,
lies wholly outside the camera's view frustum.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity
from pydrake.systems.sensors import ImageDepth32F, ImageLabel16I, ImageRgba8U

from drake_catch.contracts import CameraFrame, NoFrame, OutOfViewFrame
from drake_catch.scenario import DepthCameraConfig
from drake_catch.seeding import SeededSystem


@dataclass(frozen=True)
class _CameraState:
    frames: tuple[CameraFrame | OutOfViewFrame, ...] = ()

    def __deepcopy__(self, memo) -> _CameraState:
        return self


# Every point of Piglet's visual geometry lies within this distance of its body origin
# (models/piglet.sdf: the snout and ear tips are 0.114 m away), with margin [m].
PIGLET_BOUNDING_RADIUS_M = 0.15
# The renderer's near clipping distance (sensors/camera.py) [m].
_NEAR_CLIP_M = 0.05


def sphere_outside_view(p_C: np.ndarray, radius_m: float, config: DepthCameraConfig) -> bool:
    """Whether a sphere lies wholly outside the camera's view frustum (no pixel sees it).

    p_C is the centre in the camera frame: x right, y down, z forward.
    """
    x, y, z = (float(v) for v in p_C)
    if z + radius_m < _NEAR_CLIP_M:
        return True
    # Each image edge is a plane through the optical centre; slopes are x/z or y/z there.
    edges = ((x, -config.cx_px / config.focal_px, +1.0),
             (x, (config.width - config.cx_px) / config.focal_px, -1.0),
             (y, -config.cy_px / config.focal_px, +1.0),
             (y, (config.height - config.cy_px) / config.focal_px, -1.0))
    for lateral, slope, side in edges:
        # Signed distance to the plane lateral = slope * z, positive on the image side.
        distance = side * (lateral - slope * z) / math.hypot(1.0, slope)
        if distance < -radius_m:
            return True
    return False



def seed_opencv_rng(rng: np.random.Generator) -> None:
    """Seeds OpenCV's (per-thread) generator from rng, so cv2.randn is reproducible."""
    cv2.setRNGSeed(int(rng.integers(1, 2**31 - 1)))


def depth_noise_field(rng: np.random.Generator, depth_m: np.ndarray,
                      config: DepthCameraConfig) -> np.ndarray:
    """Zero-mean Gaussian depth errors with the D435's RMS at each pixel's depth [m]."""
    noise = np.empty(depth_m.shape, np.float32)
    seed_opencv_rng(rng)
    cv2.randn(noise, 0.0, 1.0)
    noise *= config.depth_rms_m(depth_m)
    return noise


def add_colour_noise(rng: np.random.Generator, colour: np.ndarray, std: float) -> np.ndarray:
    """Adds Gaussian noise of `std` 8-bit levels and rounds, saturating at 0 and 255.

    The image is integer, so rounding the sum equals adding the rounded noise: the
    noise is drawn straight into int16 and added with saturation.
    """
    noise = np.empty(colour.shape, np.int16)
    seed_opencv_rng(rng)
    # One channel: cv2.randn gives a multi-channel image std only in its first channel.
    cv2.randn(noise.reshape(colour.shape[0], -1), 0.0, float(std))
    return cv2.add(colour, noise, dtype=cv2.CV_8U)


def blur_kernel(blur_px: np.ndarray) -> np.ndarray | None:
    """A normalised line kernel along the image-plane displacement, or None if < 1 px."""
    length = float(np.hypot(*blur_px))
    if length < 1.0:
        return None
    size = int(math.ceil(length)) | 1
    kernel = np.zeros((size, size), np.float32)
    c = size // 2
    dx, dy = blur_px / 2.0
    cv2.line(kernel, (int(round(c - dx)), int(round(c - dy))),
             (int(round(c + dx)), int(round(c + dy))), 1.0, 1, cv2.LINE_AA)
    return kernel / kernel.sum()


def shifted_blur_kernel(blur_px: np.ndarray, shift_px: np.ndarray) -> np.ndarray | None:
    """A line kernel along blur_px whose centre moves the image by shift_px; None if no-op.

    cv2.filter2D correlates, so the line sits at -shift_px from the kernel's centre. The
    line is splatted bilinearly from points a quarter pixel apart, so its centroid (the
    shift) is exact to the subpixel.
    """
    if np.hypot(*shift_px) < 0.5:
        return blur_kernel(blur_px)
    c = int(math.ceil(max(np.abs(blur_px) / 2.0 + np.abs(shift_px)))) + 1
    kernel = np.zeros((2 * c + 1, 2 * c + 1), np.float32)
    centre = np.array([c, c], float) - shift_px
    steps = max(int(math.ceil(4.0 * float(np.hypot(*blur_px)))), 1)
    for s in np.linspace(-0.5, 0.5, steps + 1):
        x, y = centre + s * blur_px
        x0, y0 = int(math.floor(x)), int(math.floor(y))
        fx, fy = x - x0, y - y0
        kernel[y0, x0] += (1 - fx) * (1 - fy)
        kernel[y0, x0 + 1] += fx * (1 - fy)
        kernel[y0 + 1, x0] += (1 - fx) * fy
        kernel[y0 + 1, x0 + 1] += fx * fy
    return kernel / kernel.sum()


def colour_row_time_s(rows: np.ndarray, config: DepthCameraConfig) -> float:
    """When the colour sensor exposed these rows (their mean), minus the depth capture [s].

    A rolling shutter exposes row r at offset + r / height * readout, while the depth
    imagers expose every row at once; the offset says which row is in step with the
    depth (docs/sources.md, "The paper's lab").
    """
    row = float(np.mean(rows)) if len(rows) else 0.0
    return (config.colour_depth_offset_s
            + row / config.height * config.rolling_shutter_readout_s)


def apply_motion_blur(colour: np.ndarray, depth: np.ndarray, mask: np.ndarray,
                      blur_px: np.ndarray, depth_blur_px: np.ndarray,
                      shift_px: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Smears the masked object along blur_px over its inpainted background.

    `shift_px` moves the object's colour image (not its depth): where the colour was
    exposed at another time than the depth. Depth becomes invalid where the (shorter)
    depth exposure smears it partially.
    """
    kernel = (blur_kernel(blur_px) if shift_px is None
              else shifted_blur_kernel(blur_px, shift_px))
    if kernel is None or not mask.any():
        return colour, depth
    pad = kernel.shape[0] + 2
    rows, cols = np.nonzero(mask)
    r0, r1 = max(rows.min() - pad, 0), min(rows.max() + pad + 1, mask.shape[0])
    c0, c1 = max(cols.min() - pad, 0), min(cols.max() + pad + 1, mask.shape[1])
    roi = colour[r0:r1, c0:c1]
    m = mask[r0:r1, c0:c1].astype(np.float32)
    background = cv2.inpaint(roi, mask[r0:r1, c0:c1].astype(np.uint8), 3, cv2.INPAINT_TELEA)
    alpha = cv2.filter2D(m, -1, kernel)[..., None]
    foreground = cv2.filter2D(roi.astype(np.float32) * m[..., None], -1, kernel)
    blurred = foreground + (1.0 - alpha) * background.astype(np.float32)
    colour = colour.copy()
    colour[r0:r1, c0:c1] = np.clip(blurred + 0.5, 0, 255).astype(np.uint8)
    depth_kernel = blur_kernel(depth_blur_px)
    if depth_kernel is not None:
        depth_alpha = cv2.filter2D(m, -1, depth_kernel)
        depth = depth.copy()
        depth[r0:r1, c0:c1][(depth_alpha > 0.05) & (depth_alpha < 0.95)] = 0.0
    return colour, depth


def invalidate_depth(depth: np.ndarray, config: DepthCameraConfig) -> np.ndarray:
    """0 outside the range and at depth discontinuities (the D435 drops both)."""
    depth = np.where(np.isfinite(depth), depth, 0.0).astype(np.float32)
    depth[(depth < config.min_depth_m) | (depth > config.max_depth_m)] = 0.0
    kernel = np.ones((3, 3), np.uint8)
    jump = cv2.dilate(depth, kernel) - cv2.erode(np.where(depth > 0, depth, np.inf).astype(
        np.float32), kernel)
    depth[jump > config.edge_jump_m] = 0.0
    return depth


class CameraModel(SeededSystem):
    """Rendered images in; `frame` (CameraFrame | NoFrame) out, at the camera's rate."""

    def __init__(self, config: DepthCameraConfig, X_WC: RigidTransform, piglet_body_index,
                 piglet_label: int, render_every_frame: bool | None = None,
                 salt: str = "camera"):
        # A second camera takes another salt, so its noise is not the first one's.
        super().__init__(salt=salt)
        self._config = config
        self._render_every_frame = (config.render_every_frame if render_every_frame is None
                                    else render_every_frame)
        self._X_CW = X_WC.inverse()
        self._body = int(piglet_body_index)
        self._label = int(piglet_label)
        self._colour = self.DeclareAbstractInputPort(
            "color_image", AbstractValue.Make(ImageRgba8U()))
        self._depth = self.DeclareAbstractInputPort(
            "depth_image_32f", AbstractValue.Make(ImageDepth32F()))
        self._labels = self.DeclareAbstractInputPort(
            "label_image", AbstractValue.Make(ImageLabel16I()))
        self._poses = self.DeclareAbstractInputPort(
            "body_poses", AbstractValue.Make([RigidTransform()]))
        self._velocities = self.DeclareAbstractInputPort(
            "body_spatial_velocities", AbstractValue.Make([SpatialVelocity()]))
        self._state = self.DeclareAbstractState(AbstractValue.Make(_CameraState()))
        self.DeclarePeriodicUnrestrictedUpdateEvent(1.0 / config.fps, 0.0, self._capture)
        self.DeclareAbstractOutputPort(
            "frame", lambda: AbstractValue.Make(NoFrame()), self._calc_frame)

    @property
    def latency_s(self) -> float:
        return self._config.delivery_latency_s

    def piglet_may_be_in_view(self, context) -> bool:
        """False only when no pixel can see Piglet during this frame's exposure."""
        p_C = self._X_CW @ self._poses.Eval(context)[self._body].translation()
        speed = float(np.linalg.norm(self._velocities.Eval(context)[self._body].translational()))
        exposure = max(self._config.exposure_s, self._config.depth_exposure_s)
        return not sphere_outside_view(p_C, PIGLET_BOUNDING_RADIUS_M + speed * exposure,
                                       self._config)

    def image_plane_velocity(self, context) -> np.ndarray:
        """Piglet's centre's velocity in the image [px/s]."""
        p_C = self._X_CW @ self._poses.Eval(context)[self._body].translation()
        v_C = self._X_CW.rotation() @ self._velocities.Eval(context)[self._body].translational()
        if p_C[2] <= 0.05:
            return np.zeros(2)
        f = self._config.focal_px
        return f * np.array([(v_C[0] * p_C[2] - p_C[0] * v_C[2]) / p_C[2] ** 2,
                             (v_C[1] * p_C[2] - p_C[1] * v_C[2]) / p_C[2] ** 2])

    def process(self, context, colour: np.ndarray, depth: np.ndarray, labels: np.ndarray,
                index: int) -> tuple[np.ndarray, np.ndarray]:
        """The configured imperfections, applied to one ideal frame."""
        c = self._config
        rng = self.generator(context, index)
        out_of_step = c.rolling_shutter_readout_s > 0 or c.colour_depth_offset_s != 0
        if (c.motion_blur and c.exposure_s > 0) or out_of_step:
            velocity = self.image_plane_velocity(context)
            mask = labels == self._label
            shift = (velocity * colour_row_time_s(np.nonzero(mask.any(axis=1))[0], c)
                     if out_of_step else None)
            blur = c.exposure_s if c.motion_blur else 0.0
            depth_blur = c.depth_exposure_s if c.motion_blur else 0.0
            colour, depth = apply_motion_blur(colour, depth, mask, velocity * blur,
                                              velocity * depth_blur, shift)
        depth = np.where(np.isfinite(depth), depth, 0.0).astype(np.float32)
        # The D435 drops depth at true discontinuities and out of range: decide where
        # from the scene itself, then add the (per-pixel) noise to what remains.
        invalid = invalidate_depth(depth, c) <= 0 if c.invalid_depth else depth <= 0
        if c.depth_noise:
            depth = depth + depth_noise_field(rng, depth, c)
        depth[invalid] = 0.0
        if c.colour_noise and c.colour_noise_std > 0:
            colour = add_colour_noise(rng, np.ascontiguousarray(colour), c.colour_noise_std)
        return colour, depth

    def _capture(self, context, state) -> None:
        t = context.get_time()
        index = int(round(t * self._config.fps))
        if self._render_every_frame or self.piglet_may_be_in_view(context):
            frame = self._render_and_process(context, t, index)
        else:
            frame = OutOfViewFrame(capture_time_s=t, index=index)
        previous = context.get_abstract_state(self._state).get_value().frames
        # Keep what may still be in transit plus the newest delivered frame.
        kept = tuple(f for f in previous if f.capture_time_s + self.latency_s > t)
        delivered = [f for f in previous if f.capture_time_s + self.latency_s <= t]
        state.get_mutable_abstract_state(self._state).set_value(
            _CameraState(frames=(*delivered[-1:], *kept, frame)))

    def render_frame(self, context, index: int) -> CameraFrame:
        """Renders and processes one frame of the current scene (frame number `index`)."""
        return self._render_and_process(context, context.get_time(), index)

    def _render_and_process(self, context, t: float, index: int) -> CameraFrame:
        colour = np.array(self._colour.Eval(context).data[:, :, :3])
        depth = np.array(self._depth.Eval(context).data[:, :, 0], dtype=np.float32)
        labels = np.array(self._labels.Eval(context).data[:, :, 0])
        colour, depth = self.process(context, colour, depth, labels, index)
        colour.setflags(write=False)
        depth.setflags(write=False)
        return CameraFrame(capture_time_s=t, index=index, colour=colour, depth_m=depth)

    def _calc_frame(self, context, output) -> None:
        now = context.get_time()
        for frame in reversed(context.get_abstract_state(self._state).get_value().frames):
            if frame.capture_time_s + self.latency_s <= now + 1e-12:
                output.set_value(frame)
                return
        output.set_value(NoFrame())
