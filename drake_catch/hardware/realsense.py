"""The D435 through librealsense: simulated frames recorded, read back as a camera's are.

`write_recording` puts a run's `CameraFrame`s into a librealsense recording (a ROS 2 bag,
`.db3`, the format of librealsense 2.57 and newer) through a software device with the
D435's two streams: colour (rgb8) and depth (z16 at the D435's default 1 mm unit), with
the camera's intrinsics and each frame's capture time as its timestamp. The simulated
depth is already aligned to colour, so it is written with the colour intrinsics and an
identity extrinsic. `RealSenseReader` reads a recording or a live D435 the same way:
a `rs.pipeline`, depth aligned to colour with `rs.align` (unless it already is), the
stream's own intrinsics checked against the scenario's camera, frames out as
`CameraFrame`s. Needs the `realsense` extra (`pip install 'drake-catch[realsense]'`,
pyrealsense2).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator
from pathlib import Path

import numpy as np

from drake_catch.contracts import CameraFrame
from drake_catch.scenario import DepthCameraConfig

# The D435's default depth unit (rs.option.depth_units) [m].
DEPTH_UNIT_M = 0.001
RECORDING_SUFFIX = ".db3"
CAMERA_NAME = "Intel RealSense D435 (drake-catch simulated)"
# How far the stream's intrinsics may be from the scenario's before the frames are refused:
# a D435's factory calibration puts fx 606-612 and the centre within a few pixels [px].
INTRINSICS_TOLERANCE_PX = 8.0


class RealSenseError(RuntimeError):
    """A recording or camera that cannot serve as the scenario's D435; says which value."""


def _realsense():
    try:
        import pyrealsense2
    except ImportError as error:
        raise RealSenseError("the D435 needs pyrealsense2: pip install"
                             " 'drake-catch[realsense]'") from error
    return pyrealsense2


def _intrinsics(rs, config: DepthCameraConfig):
    intrinsics = rs.intrinsics()
    intrinsics.width, intrinsics.height = config.width, config.height
    intrinsics.fx = intrinsics.fy = config.focal_px
    intrinsics.ppx, intrinsics.ppy = config.cx_px, config.cy_px
    intrinsics.model = rs.distortion.brown_conrady
    intrinsics.coeffs = [0.0] * 5
    return intrinsics


def _stream(rs, sensor, kind, uid: int, fmt, bytes_per_pixel: int, config: DepthCameraConfig):
    stream = rs.video_stream()
    stream.type, stream.index, stream.uid = kind, 0, uid
    stream.width, stream.height, stream.fps = config.width, config.height, round(config.fps)
    stream.bpp, stream.fmt = bytes_per_pixel, fmt
    stream.intrinsics = _intrinsics(rs, config)
    return sensor.add_video_stream(stream)


def depth_to_units(depth_m: np.ndarray) -> np.ndarray:
    """Metres to the D435's z16 counts (0 stays invalid; beyond 65.535 m is invalid)."""
    counts = np.rint(np.nan_to_num(depth_m, nan=0.0) / DEPTH_UNIT_M)
    return np.where((counts > 0) & (counts <= 0xFFFF), counts, 0).astype(np.uint16)


def write_recording(path: Path, frames: Iterable[CameraFrame],
                    config: DepthCameraConfig) -> int:
    """Writes the frames to a librealsense recording; returns how many were written."""
    rs = _realsense()
    path = Path(path)
    if path.suffix != RECORDING_SUFFIX:
        raise RealSenseError(f"{path}: a librealsense recording ends in {RECORDING_SUFFIX}"
                             " (a ROS 2 bag, librealsense 2.57 and newer)")
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_name(path.stem + ".partial" + RECORDING_SUFFIX)
    partial.unlink(missing_ok=True)
    device = rs.software_device()
    device.register_info(rs.camera_info.name, CAMERA_NAME)
    depth_sensor = device.add_sensor("Stereo Module")
    colour_sensor = device.add_sensor("RGB Camera")
    depth_profile = _stream(rs, depth_sensor, rs.stream.depth, 0, rs.format.z16, 2, config)
    colour_profile = _stream(rs, colour_sensor, rs.stream.color, 1, rs.format.rgb8, 3, config)
    depth_sensor.add_read_only_option(rs.option.depth_units, DEPTH_UNIT_M)
    identity = rs.extrinsics()
    identity.rotation, identity.translation = [1, 0, 0, 0, 1, 0, 0, 0, 1], [0, 0, 0]
    depth_profile.register_extrinsics_to(colour_profile, identity)
    recorder = rs.recorder(str(partial), device)
    depth_sensor.open(depth_profile)
    colour_sensor.open(colour_profile)
    depth_sensor.start(lambda frame: None)
    colour_sensor.start(lambda frame: None)
    written = 0
    try:
        for frame in frames:
            _check_shape(frame, config)
            for sensor, profile, pixels, size in (
                    (depth_sensor, depth_profile, depth_to_units(frame.depth_m), 2),
                    (colour_sensor, colour_profile, np.ascontiguousarray(frame.colour), 3)):
                software = rs.software_video_frame()
                software.pixels, software.bpp, software.stride = pixels, size, size * config.width
                software.timestamp = 1e3 * frame.capture_time_s
                software.domain = rs.timestamp_domain.hardware_clock
                software.frame_number = frame.index
                software.profile = profile.as_video_stream_profile()
                sensor.on_video_frame(software)
            written += 1
    finally:
        for sensor in (depth_sensor, colour_sensor):
            sensor.stop()
            sensor.close()
        del recorder  # closes the bag
    partial.replace(path)
    return written


def _already_aligned(depth, colour) -> bool:
    """Whether the depth stream has the colour's intrinsics and sits where the colour does."""
    a, b = depth.get_intrinsics(), colour.get_intrinsics()
    same = ((a.width, a.height, a.fx, a.fy, a.ppx, a.ppy) == (b.width, b.height, b.fx, b.fy,
                                                              b.ppx, b.ppy)
            and not any(a.coeffs) and not any(b.coeffs))
    extrinsics = depth.get_extrinsics_to(colour)
    return same and np.allclose(extrinsics.rotation, np.eye(3).ravel()) and np.allclose(
        extrinsics.translation, 0.0)


def _check_shape(frame: CameraFrame, config: DepthCameraConfig) -> None:
    size = (config.height, config.width)
    if frame.colour.shape != (*size, 3) or frame.depth_m.shape != size:
        raise RealSenseError(f"frame {frame.index}: colour {frame.colour.shape}, depth"
                             f" {frame.depth_m.shape}, expected the camera's {size}")


class RealSenseReader:
    """Colour with depth aligned to it, from a recording (`source` a path) or a live D435.

    `time_origin_s` is subtracted from each frame's timestamp: 0 for a recording this
    package wrote (its timestamps are simulation times), None to start a live camera's
    frames at 0.
    """

    def __init__(self, config: DepthCameraConfig, source: Path | None = None,
                 time_origin_s: float | None = 0.0):
        rs = self._rs = _realsense()
        self._config = config
        self._origin_s = time_origin_s
        rs_config = rs.config()
        if source is not None:
            source = Path(source)
            if not source.is_file():
                raise RealSenseError(f"{source}: no such recording")
            rs_config.enable_device_from_file(str(source), repeat_playback=False)
        else:
            rs_config.enable_stream(rs.stream.color, config.width, config.height,
                                    rs.format.rgb8, round(config.fps))
            rs_config.enable_stream(rs.stream.depth, config.width, config.height,
                                    rs.format.z16, round(config.fps))
        self._pipeline = rs.pipeline()
        try:
            profile = self._pipeline.start(rs_config)
        except RuntimeError as error:
            raise RealSenseError(f"{source or 'the D435'}: {error}") from error
        device = profile.get_device()
        if source is not None:
            device.as_playback().set_real_time(False)  # every frame, not real-time pace
        self.depth_scale_m = device.first_depth_sensor().get_depth_scale()
        colour = profile.get_stream(rs.stream.color).as_video_stream_profile()
        self.intrinsics = colour.get_intrinsics()
        self._check_intrinsics(source or "the D435")
        depth = profile.get_stream(rs.stream.depth).as_video_stream_profile()
        # Depth already in the colour's geometry (a recording of ours) is served as it is:
        # rs.align's reprojection of an identity map leaves holes (5 % of the pixels).
        self._align = None if _already_aligned(depth, colour) else rs.align(rs.stream.color)

    def _check_intrinsics(self, where) -> None:
        c, i = self._config, self.intrinsics
        if (i.width, i.height) != (c.width, c.height):
            raise RealSenseError(f"{where}: colour {i.width}x{i.height}, the scenario's"
                                 f" camera.width x camera.height is {c.width}x{c.height}")
        for key, mine, theirs in (("focal_px", c.focal_px, i.fx), ("focal_px", c.focal_px, i.fy),
                                  ("cx_px", c.cx_px, i.ppx), ("cy_px", c.cy_px, i.ppy)):
            if not math.isclose(mine, theirs, abs_tol=INTRINSICS_TOLERANCE_PX):
                raise RealSenseError(f"{where}: the stream's intrinsics give {theirs:.1f} px,"
                                     f" the scenario's camera.{key} is {mine:g}: calibrate"
                                     " the scenario to the camera")

    def frames(self, timeout_s: float = 1.0) -> Iterator[CameraFrame]:
        """Each frame pair in turn, until a recording ends (or a camera stops sending).

        librealsense's playback sometimes loses a recording's first frame (1 of 15 reads
        of a 20-frame recording here); every later one comes, once, colour with its depth.
        """
        last_number = None
        try:
            while True:
                ok, frameset = self._pipeline.try_wait_for_frames(int(1e3 * timeout_s))
                if not ok:
                    return
                aligned = frameset if self._align is None else self._align.process(frameset)
                depth, colour = aligned.get_depth_frame(), aligned.get_color_frame()
                if not depth or not colour:
                    continue
                # The depth imagers' global shutter is the frame's time (the camera model's).
                stamp_s = depth.get_timestamp() / 1e3
                # The syncer also pairs a new depth frame with the colour frame before
                # it, then with its own: only a pair within half a frame is one frame,
                # and each depth frame is served once.
                if (abs(colour.get_timestamp() / 1e3 - stamp_s) > 0.5 / self._config.fps
                        or depth.get_frame_number() == last_number):
                    continue
                last_number = depth.get_frame_number()
                if self._origin_s is None:
                    self._origin_s = stamp_s
                depth_m = np.asanyarray(depth.get_data()).astype(np.float32) * np.float32(
                    self.depth_scale_m)
                rgb = np.array(colour.get_data(), dtype=np.uint8)
                depth_m.setflags(write=False)
                rgb.setflags(write=False)
                yield CameraFrame(capture_time_s=stamp_s - self._origin_s,
                                  index=int(depth.get_frame_number()), colour=rgb,
                                  depth_m=depth_m)
        finally:
            self.close()

    def close(self) -> None:
        if self._pipeline is not None:
            self._pipeline.stop()
            self._pipeline = None
