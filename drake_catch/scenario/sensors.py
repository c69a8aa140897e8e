"""The sensors' sections (`camera`, `side_camera`, `radar`): the D435 and the IWR1443."""

# No `from __future__ import annotations`: yaml_load_typed reads the field types.
import math
from dataclasses import dataclass, field

from drake_catch.scenario.errors import require

# The largest believed-minus-true mounting error a scenario may state [m], [deg].
MAX_CALIBRATION_OFFSET_M = 0.10
MAX_CALIBRATION_ANGLE_DEG = 10.0


def _validate_mounting(sensor, where: str, key: str) -> None:
    """A frame rate, a position [X, Y, Z] and a calibration error of a mis-calibration."""
    require(math.isfinite(sensor.fps) and 0 < sensor.fps <= 1000, where, f"{key}.fps",
            "a frame rate in (0, 1000] Hz", sensor.fps)
    require(len(sensor.position_m) == 3, where, f"{key}.position_m",
            "three numbers [X, Y, Z]", sensor.position_m)
    for name, limit in (("translation_m", MAX_CALIBRATION_OFFSET_M),
                        ("rotation_deg", MAX_CALIBRATION_ANGLE_DEG)):
        value = getattr(sensor.calibration_error, name)
        require(len(value) == 3 and all(math.isfinite(v) and abs(v) <= limit for v in value),
                where, f"{key}.calibration_error.{name}",
                f"three numbers of at most {limit:g} each (a sensor further from where "
                "it is believed to be is mis-mounted, not mis-calibrated)", value)


@dataclass
class CalibrationErrorConfig:
    """Believed minus true sensor mounting: perception uses the believed pose."""

    # In the paper frame [m], and roll-pitch-yaw about the sensor's own axes [deg].
    translation_m: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    rotation_deg: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])


def _camera_calibration_error() -> CalibrationErrorConfig:
    return CalibrationErrorConfig(translation_m=[0.012, -0.008, 0.015],
                                  rotation_deg=[0.6, -0.8, 0.4])


def _radar_calibration_error() -> CalibrationErrorConfig:
    return CalibrationErrorConfig(translation_m=[-0.010, 0.015, 0.008],
                                  rotation_deg=[-0.5, 0.7, -0.9])


@dataclass
class DepthCameraConfig:
    """Intel RealSense D435 at 640x480 (docs/sources.md), depth aligned to colour."""

    fps: float = 30.0
    width: int = 640
    height: int = 480
    # Colour stream at 640x480: fx ~ fy ~ 606-612 px, cx ~ 314-327, cy ~ 238-240.
    focal_px: float = 610.0
    cx_px: float = 320.0
    cy_px: float = 240.0
    # Mounted at the paper origin, looking along +Z, tilted up 30 deg: with its 43 deg
    # vertical field of view it sees the lob from ~0.15 s after release to ~0.3 s
    # before the catch (the toy passes above it at the end).
    position_m: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    pitch_deg: float = 30.0
    # Turned about the vertical from +Z (the thrower) [deg]: +90 looks along +X.
    yaw_deg: float = 0.0
    # Depth range about 0.11 m to 10 m.
    min_depth_m: float = 0.11
    max_depth_m: float = 10.0
    # RMS depth error z^2 * subpixel / (f * B), f of the depth stream, B = 50 mm.
    depth_noise: bool = True
    depth_subpixel: float = 0.08
    depth_focal_px: float = 385.0
    baseline_m: float = 0.05
    # Invalid (0) depth beyond the range and where depth jumps (object edges).
    invalid_depth: bool = True
    edge_jump_m: float = 0.1
    # Gaussian colour noise, in 8-bit levels.
    colour_noise: bool = True
    colour_noise_std: float = 2.0
    # Motion blur over the colour exposure (manual exposure up to about 10 ms), and
    # the depth imagers' shorter global-shutter exposure (under 6 ms in office light).
    motion_blur: bool = True
    exposure_s: float = 0.010
    depth_exposure_s: float = 0.004
    # The colour module's rolling shutter: row r is exposed offset + r / height * readout
    # after the depth imagers' global-shutter capture. 0 (the default): every row at
    # once, colour and depth in step. A D435 at 30 fps reads its colour rows over about
    # the frame period (docs/sources.md, "The paper's lab").
    rolling_shutter_readout_s: float = 0.0
    # When the colour's first row is exposed, after the depth capture (negative: before);
    # -readout / 2 puts colour and depth in step at the middle row.
    colour_depth_offset_s: float = 0.0
    # Capture-to-host latency (reports: ~9 ms to 60-140 ms).
    latency: bool = True
    capture_latency_s: float = 0.030
    # Render and process frames in which Piglet cannot be in view. The colour filter
    # finds nothing in them, so by default they are skipped; the CNN localiser and
    # `--frames` always get every frame.
    render_every_frame: bool = False
    calibration_error: CalibrationErrorConfig = field(default_factory=_camera_calibration_error)

    @property
    def delivery_latency_s(self) -> float:
        """When a frame reaches the localisers after its capture [s] (0 with latency off)."""
        return self.capture_latency_s if self.latency else 0.0

    def depth_rms_m(self, depth_m):
        """The RMS depth error at each depth [m], z^2 subpixel / (f B) (docs/sources.md).

        The localisers weigh their detections by it; the camera model draws its noise.
        """
        return depth_m**2 * self.depth_subpixel / (self.depth_focal_px * self.baseline_m)

    def validate(self, where: str, key: str = "camera") -> None:
        """Its mounting, and the image, depth range, exposure and latency it can have."""
        _validate_mounting(self, where, key)
        require(16 <= self.width <= 4096 and 16 <= self.height <= 4096, where,
                f"{key}.width/height", "16 to 4096 pixels", [self.width, self.height])
        require(0 < self.min_depth_m < self.max_depth_m, where, f"{key}.max_depth_m",
                f"greater than {key}.min_depth_m > 0", self.max_depth_m)
        require(self.exposure_s >= 0 and self.depth_exposure_s >= 0
                and self.capture_latency_s >= 0, where,
                f"{key}.exposure_s/depth_exposure_s/capture_latency_s", "numbers >= 0",
                [self.exposure_s, self.depth_exposure_s, self.capture_latency_s])
        frame_s = 1.0 / self.fps
        require(0 <= self.rolling_shutter_readout_s <= frame_s
                and abs(self.colour_depth_offset_s) <= frame_s, where,
                f"{key}.rolling_shutter_readout_s/colour_depth_offset_s",
                f"a readout from 0 to the frame period 1/{key}.fps = {frame_s:.4g} s and an "
                "offset of at most that either way",
                [self.rolling_shutter_readout_s, self.colour_depth_offset_s])
        require(self.exposure_s < frame_s and self.depth_exposure_s < frame_s, where,
                f"{key}.exposure_s/depth_exposure_s",
                f"exposures shorter than the frame period 1/{key}.fps = {frame_s:.4g} s",
                [self.exposure_s, self.depth_exposure_s])
        require(math.isfinite(self.yaw_deg) and math.isfinite(self.pitch_deg), where,
                f"{key}.pitch_deg/yaw_deg", "finite angles", [self.pitch_deg, self.yaw_deg])


def _side_camera() -> DepthCameraConfig:
    """A second D435 beside the flight's end, 1.5 m to +X, looking across it (along -X).

    Its 55 x 43 deg view spans Z -0.45 to 1.15 m and Y about 0 to 1.1 m at X = 0: the
    last 1.6 m of the flight and the interception plane, where the main camera has lost
    Piglet. Its calibration error is another draw of the paper's 1-1.5 cm, 0.4-0.9 deg.
    """
    return DepthCameraConfig(position_m=[1.5, 0.55, 0.35], pitch_deg=0.0, yaw_deg=-90.0,
                        calibration_error=CalibrationErrorConfig(
                            translation_m=[-0.010, 0.012, 0.009],
                            rotation_deg=[-0.5, 0.6, 0.7]))


@dataclass
class RadarConfig:
    """TI IWR1443 detected-object output with the short-chirp configuration (docs/sources.md)."""

    fps: float = 30.0
    # Beside the camera; its boresight along +Z, tilted up.
    position_m: list[float] = field(default_factory=lambda: [0.08, -0.05, 0.0])
    pitch_deg: float = 25.0
    # Chirp (calc): 7 + 33 us, 60 MHz/us, 128 samples at 5 Msps, 32 loops, 3 TX.
    max_range_m: float = 11.3
    range_resolution_m: float = 0.098
    max_velocity_m_s: float = 8.1
    velocity_resolution_m_s: float = 0.51
    # Field of view of the detections [deg], half angles.
    azimuth_half_fov_deg: float = 60.0
    elevation_half_fov_deg: float = 40.0
    # Noise: range, azimuth 1-3 deg after calibration, elevation far worse.
    range_noise_m: float = 0.03
    azimuth_noise_deg: float = 1.5
    elevation_noise_deg: float = 6.0
    velocity_noise_m_s: float = 0.1
    # A weak plush reflector: SNR falls as R^-4; detections above a CFAR threshold.
    piglet_snr_at_1m_db: float = 38.0
    detection_threshold_db: float = 10.0
    max_detection_probability: float = 0.85
    # Static clutter points per frame, and mean ghost points near the sensor.
    static_clutter_points: int = 6
    ghost_points_mean: float = 1.5
    calibration_error: CalibrationErrorConfig = field(default_factory=_radar_calibration_error)

    def validate(self, where: str, key: str = "radar") -> None:
        """Its mounting."""
        _validate_mounting(self, where, key)
