"""The D435 camera model and the colour-filter localiser."""

import math

import numpy as np
import pytest

from drake_catch.contracts import CameraFrame, Detection, NoDetection, OutOfViewFrame
from drake_catch.scenario import DepthCameraConfig, PerceptionConfig
from drake_catch.sensors.camera_model import (
    add_colour_noise,
    apply_motion_blur,
    blur_kernel,
    colour_row_time_s,
    depth_noise_field,
)
from tests.sensor_rig import make_camera_rig

DATASHEET_RMS_M = {2.0: 0.017, 4.0: 0.066}  # docs/sources.md, f = 385 px


def _on_axis(rig, distance_m):
    """A point `distance_m` along the camera's view axis, in the paper frame."""
    return rig.X_PC @ np.array([0.0, 0.0, distance_m])


def test_depth_rms_model_matches_the_d435_datasheet_table():
    config = DepthCameraConfig()
    for z, rms in DATASHEET_RMS_M.items():
        assert float(config.depth_rms_m(np.array(z))) == pytest.approx(rms, abs=0.001)


def test_depth_noise_has_the_rms_models_spread_at_each_depth():
    config = DepthCameraConfig()
    depth = np.where(np.arange(480)[:, None] < 240, 2.0, 4.0) * np.ones((480, 640), np.float32)
    noise = depth_noise_field(np.random.default_rng(3), depth.astype(np.float32), config)
    for z in (2.0, 4.0):
        sample, rms = noise[depth == z], float(config.depth_rms_m(np.array(z)))
        # 153600 draws: the standard error of the spread is 0.2 %.
        assert np.std(sample) == pytest.approx(rms, rel=0.02)
        assert abs(np.mean(sample)) < 0.01 * rms


def test_colour_noise_is_rounded_gaussian_and_saturates():
    rng = np.random.default_rng(4)
    grey = np.full((480, 640, 3), 128, np.uint8)
    difference = add_colour_noise(rng, grey, 2.0).astype(float) - 128
    # Rounding adds a uniform error of variance 1/12 to the Gaussian's 4.
    for channel in range(3):
        spread = np.std(difference[..., channel])
        assert spread == pytest.approx(math.sqrt(4 + 1 / 12), rel=0.01)
    assert abs(np.mean(difference)) < 0.01
    assert np.all(difference == np.round(difference))
    white = add_colour_noise(rng, np.full((10, 10, 3), 255, np.uint8), 2.0)
    black = add_colour_noise(rng, np.zeros((10, 10, 3), np.uint8), 2.0)
    assert white.min() < 255 and black.max() > 0 and white.dtype == black.dtype == np.uint8
    again = add_colour_noise(np.random.default_rng(4), grey, 2.0)
    assert np.array_equal(again.astype(float) - 128, difference)


@pytest.fixture(scope="module")
def rig():
    return make_camera_rig()


@pytest.mark.parametrize("distance_m", [2.0, 3.0, 4.0, 5.0])
def test_colour_filter_error_on_axis_is_a_few_centimetres(rig, distance_m):
    """Median over 8 noisy frames of |detection - true centre|, blur off (still toy).

    Measured: 3.1, 3.2, 3.1 and 3.4 cm at 2, 3, 4 and 5 m (the filter finds the toy's
    visible surface, not its centre), against a D435 depth RMS of 1.7-10 cm there: the
    median over the mask's pixels averages the depth noise away, so a bias or a noise
    model of the wrong scale shows here.
    """
    target = _on_axis(rig, distance_m)
    errors = []
    for seed in range(8):
        detection, _ = rig.detect(target, seed=seed)
        assert isinstance(detection, Detection)
        errors.append(math.dist(detection.position_m, target))
    assert 0.02 <= np.median(errors) <= 0.042


def test_motion_blur_grows_the_error(rig):
    """Same toy, same noise seeds, 9.4 m/s mostly upward at 2 m (the paper's vertical
    blur, about 25 px in 10 ms): the colour filter's median error grows by millimetres,
    since pink smeared over the wall keeps the wall's depth."""
    target = _on_axis(rig, 2.0)
    sharp, blurred = [], []
    for seed in range(6):
        moving, _ = rig.detect(target, VELOCITY, seed=seed)  # blur on in the default
        sharp.append(math.dist(rig_no_blur_detect(target, seed).position_m, target))
        blurred.append(math.dist(moving.position_m, target))
    assert np.median(blurred) > np.median(sharp) + 0.003


VELOCITY = (0.0, 8.0, -5.0)
_NO_BLUR = {}


def rig_no_blur_detect(target, seed):
    if "rig" not in _NO_BLUR:
        config = DepthCameraConfig()
        config.motion_blur = False
        _NO_BLUR["rig"] = make_camera_rig(config)
    detection, _ = _NO_BLUR["rig"].detect(target, VELOCITY, seed=seed)
    return detection


def test_out_of_view_and_out_of_range_give_no_detection(rig):
    # Behind the camera: the frame is not rendered, and the filter says why.
    behind, frame = rig.detect(np.array([0.0, 0.2, -3.0]))
    assert isinstance(frame, OutOfViewFrame) and frame.capture_time_s == 0.0
    assert isinstance(behind, NoDetection) and behind.reason == "Piglet out of view"
    # Rendered anyway, the image has no pink pixel: the same answer, for another reason.
    config = DepthCameraConfig()
    config.render_every_frame = True
    rendered, frame = make_camera_rig(config).detect(np.array([0.0, 0.2, -3.0]))
    assert isinstance(frame, CameraFrame)
    assert isinstance(rendered, NoDetection) and rendered.reason == "no pixel in range"


def _pink_square(size: int = 60):
    """A grey size x size frame (depth 5 m) with a 10 px pink square (2 m) in the middle."""
    square = slice(size // 2 - 5, size // 2 + 5)
    colour = np.full((size, size, 3), 50, np.uint8)
    colour[square, square] = (240, 100, 170)
    depth = np.full((size, size), 5.0, np.float32)
    depth[square, square] = 2.0
    mask = np.zeros((size, size), bool)
    mask[square, square] = True
    return colour, depth, mask


def test_blur_kernel_and_compositing():
    assert blur_kernel(np.array([0.4, 0.3])) is None  # under a pixel: no blur
    kernel = blur_kernel(np.array([0.0, 10.0]))
    assert kernel.sum() == pytest.approx(1.0) and kernel.shape[0] >= 10
    colour, depth, mask = _pink_square(40)
    blurred, blurred_depth = apply_motion_blur(colour, depth, mask, np.array([0.0, 10.0]),
                                               np.array([0.0, 4.0]))
    # The smear reaches beyond the object vertically, not sideways.
    assert blurred[10, 20].astype(int).sum() > colour[10, 20].astype(int).sum()
    assert np.array_equal(blurred[20, 5], colour[20, 5])
    assert (blurred_depth == 0).any()  # partial smear: invalid depth


def _pink_centroid(colour: np.ndarray) -> np.ndarray:
    """(column, row) of the red excess over the grey background, weighted."""
    weight = np.clip(colour[..., 0].astype(float) - 50.0, 0.0, None)
    rows, cols = np.indices(weight.shape)
    return np.array([(weight * cols).sum(), (weight * rows).sum()]) / weight.sum()


@pytest.mark.parametrize("blur, shift", [((0.0, 0.0), (0.0, 9.0)), ((0.0, 8.0), (-6.0, 4.0)),
                                         ((5.0, 0.0), (3.0, -7.0))])
def test_an_out_of_step_colour_image_moves_piglet_and_leaves_its_depth(blur, shift):
    colour, depth, mask = _pink_square()
    moved, moved_depth = apply_motion_blur(colour, depth, mask, np.array(blur),
                                           np.zeros(2), np.array(shift))
    # The colour's centroid moves by the shift (to the pixel), the depth stays put.
    assert _pink_centroid(moved) - _pink_centroid(colour) == pytest.approx(shift, abs=0.3)
    assert np.array_equal(moved_depth, depth)
    # Where Piglet was and no longer is, the background shows through.
    column, row = 29 - int(np.sign(shift[0])) * 4, 29 - int(np.sign(shift[1])) * 4
    if abs(shift[0]) >= 8 or abs(shift[1]) >= 8:
        assert moved[row, column, 0] < 120


def test_without_a_shift_the_blur_is_unchanged():
    colour, depth, mask = _pink_square()
    plain = apply_motion_blur(colour, depth, mask, np.array([0.0, 10.0]), np.array([0.0, 4.0]))
    zero = apply_motion_blur(colour, depth, mask, np.array([0.0, 10.0]), np.array([0.0, 4.0]),
                             np.zeros(2))
    assert np.array_equal(plain[0], zero[0]) and np.array_equal(plain[1], zero[1])


def test_a_rolling_shutter_exposes_lower_rows_later():
    config = DepthCameraConfig(rolling_shutter_readout_s=0.030, colour_depth_offset_s=0.002)
    assert colour_row_time_s(np.array([0]), config) == pytest.approx(0.002)
    assert colour_row_time_s(np.array([230, 250]), config) == pytest.approx(0.017)
    assert colour_row_time_s(np.array([479]), config) == pytest.approx(0.002 + 0.030 * 479 / 480)
    assert colour_row_time_s(np.array([]), config) == pytest.approx(0.002)
    assert colour_row_time_s(np.array([400]), DepthCameraConfig()) == 0.0


@pytest.mark.parametrize("colour, depth, reason", [
    (np.zeros((480, 640, 3), np.uint8), np.full((480, 640), 3.0, np.float32),
     "no pixel in range"),
    (np.zeros((0, 0, 3), np.uint8), np.zeros((0, 0), np.float32), "unusable image"),
    (np.full((480, 640, 3), (245, 107, 173), np.uint8), np.zeros((480, 640), np.float32),
     "no valid depth"),
    (np.full((480, 640, 3), (245, 107, 173), np.uint8),
     np.full((480, 640), np.nan, np.float32), "no valid depth"),
])
def test_bad_images_give_no_detection(rig, colour, depth, reason):
    result = rig.localizer.locate(CameraFrame(0.5, 15, colour, depth))
    assert isinstance(result, NoDetection)
    assert result.reason == reason and result.capture_time_s == 0.5


def test_the_pink_range_holds_piglet_and_not_skin():
    import cv2

    perception = PerceptionConfig()
    skin = cv2.cvtColor(np.array([[[230, 168, 153]]], np.uint8), cv2.COLOR_RGB2HSV)[0, 0]
    pink = cv2.cvtColor(np.array([[[245, 107, 173]]], np.uint8), cv2.COLOR_RGB2HSV)[0, 0]
    inside = [lo <= v <= hi for v, lo, hi in zip(pink, perception.hsv_lower,
                                                  perception.hsv_upper)]
    outside = [lo <= v <= hi for v, lo, hi in zip(skin, perception.hsv_lower,
                                                   perception.hsv_upper)]
    assert all(inside) and not all(outside)


def _piglet_beside(rig, distractor_rgb) -> tuple[object, np.ndarray]:
    """A synthetic frame: Piglet's pink disc at 3 m right of centre, a disc of another
    colour and the same size at 2 m left of it; the detection, and Piglet's true centre
    back-projected with the pinhole model."""
    config = DepthCameraConfig()
    colour = np.full((480, 640, 3), (90, 90, 90), np.uint8)
    depth = np.full((480, 640), 6.0, np.float32)
    rows, cols = np.mgrid[0:480, 0:640]
    pink = (rows - 240) ** 2 + (cols - 420) ** 2 <= 15 ** 2
    other = (rows - 240) ** 2 + (cols - 220) ** 2 <= 15 ** 2
    colour[pink], depth[pink] = (245, 107, 173), 3.0
    colour[other], depth[other] = distractor_rgb, 2.0
    p_C = np.array([(420 - config.cx_px) * 3.0 / config.focal_px,
                    (240 - config.cy_px) * 3.0 / config.focal_px, 3.0])
    return rig.localizer.locate(CameraFrame(0.5, 15, colour, depth)), rig.X_PC @ p_C


# Objects a lab holds, in sRGB, with their OpenCV hue (0-179) and saturation: outside
# the default range H 155-179, S >= 80, V >= 50 by hue or by saturation.
@pytest.mark.parametrize("name, rgb", [
    ("blue", (40, 80, 200)),          # H 113
    ("violet", (138, 43, 226)),       # H 135
    ("magenta", (255, 0, 255)),       # H 150, just below the range
    ("red", (220, 30, 30)),           # H 0
    ("orange", (255, 140, 0)),        # H 16
    ("light pink", (255, 182, 193)),  # H 175, S 73: too pale
    ("pale rose", (240, 200, 210)),   # H 173, S 43
    ("the thrower's skin", (230, 168, 153)),  # H 6
])
def test_the_colour_filter_ignores_hues_outside_its_range(rig, name, rgb):
    detection, piglet = _piglet_beside(rig, rgb)
    assert isinstance(detection, Detection), name
    assert np.allclose(detection.position_m, piglet, atol=0.005), name


@pytest.mark.parametrize("name, rgb", [
    ("hot pink", (255, 105, 180)),  # H 165
    ("deep pink", (255, 20, 147)),  # H 164
    ("crimson", (220, 20, 60)),     # H 174
])
def test_a_pink_or_crimson_object_in_view_pulls_the_colour_filter_off(rig, name, rgb):
    # The paper's filter keeps every pixel in the range and takes the median: an object
    # of Piglet's own hues is part of its "Piglet" (a known limit of the baseline).
    detection, piglet = _piglet_beside(rig, rgb)
    assert not (isinstance(detection, Detection)
                and np.allclose(detection.position_m, piglet, atol=0.05)), name
