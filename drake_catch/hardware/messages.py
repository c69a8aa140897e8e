"""The sensor streams as Drake's own LCM messages, for a station and a catcher in two processes.

A camera frame is an `lcmt_image_array` of two images, colour (RGB, uint8) and depth
(float32 metres, 0 invalid), each zlib-compressed (lossless), stamped with the capture
time in microseconds and the frame number in the header's `seq`. A radar frame is an
`lcmt_point_cloud` with one float64 field each for x, y, z (the radar's frame), the
radial velocity and the SNR. The Panda's own messages are drake-franka-driver's
(`lcmt_panda_status` / `lcmt_panda_command`, pydrake.manipulation's senders and
receivers). Times cross as integer microseconds, as on any LCM bus.
"""

from __future__ import annotations

import zlib

import numpy as np
from drake import (
    lcmt_header,
    lcmt_image,
    lcmt_image_array,
    lcmt_point_cloud,
    lcmt_point_cloud_field,
)

from drake_catch.contracts import CameraFrame, RadarFrame, RadarPoint

CAMERA_CHANNEL = "DRAKE_CATCH_D435"
RADAR_CHANNEL = "DRAKE_CATCH_IWR1443"
CAMERA_FRAME_NAME = "d435_colour_optical"
RADAR_FRAME_NAME = "iwr1443"
RADAR_FIELDS = ("x", "y", "z", "radial_velocity", "snr")


class MessageError(ValueError):
    """A message that is not the stream it is read as: which field, what it holds."""


def to_utime(time_s: float) -> int:
    """Seconds as LCM's integer microseconds (read back as utime / 1e6: exact to 1 us)."""
    return int(round(time_s * 1e6))


def rebase_utime(message: lcmt_image_array | lcmt_point_cloud, origin_utime: int) -> None:
    """Counts a stream message's stamps from `origin_utime` (whole microseconds, in place)."""
    if isinstance(message, lcmt_point_cloud):
        message.utime -= origin_utime
        return
    message.header.utime -= origin_utime
    for image in message.images:
        image.header.utime -= origin_utime


def _image(pixels: np.ndarray, pixel_format: int, channel_type: int, utime: int,
           seq: int) -> lcmt_image:
    image = lcmt_image()
    image.header = _header(utime, seq, CAMERA_FRAME_NAME)
    image.height, image.width = pixels.shape[:2]
    image.row_stride = pixels.strides[0]
    image.data = zlib.compress(np.ascontiguousarray(pixels).tobytes(), 1)
    image.size = len(image.data)
    image.bigendian = False
    image.pixel_format, image.channel_type = pixel_format, channel_type
    image.compression_method = lcmt_image.COMPRESSION_METHOD_ZLIB
    return image


def _header(utime: int, seq: int, frame_name: str) -> lcmt_header:
    header = lcmt_header()
    header.utime, header.seq, header.frame_name = utime, seq, frame_name
    return header


def camera_frame_message(frame: CameraFrame) -> lcmt_image_array:
    """A camera frame as Drake's image array: colour, then depth."""
    utime = to_utime(frame.capture_time_s)
    message = lcmt_image_array()
    message.header = _header(utime, frame.index, CAMERA_FRAME_NAME)
    message.images = [
        _image(np.asarray(frame.colour, dtype=np.uint8), lcmt_image.PIXEL_FORMAT_RGB,
               lcmt_image.CHANNEL_TYPE_UINT8, utime, frame.index),
        _image(np.asarray(frame.depth_m, dtype=np.float32), lcmt_image.PIXEL_FORMAT_DEPTH,
               lcmt_image.CHANNEL_TYPE_FLOAT32, utime, frame.index)]
    message.num_images = len(message.images)
    return message


def _pixels(image: lcmt_image, which: str, pixel_format: int, channel_type: int,
            dtype, channels: int) -> np.ndarray:
    if (image.pixel_format, image.channel_type) != (pixel_format, channel_type):
        raise MessageError(f"the {which} image has pixel format {image.pixel_format} and"
                           f" channel type {image.channel_type}, expected {pixel_format}"
                           f" and {channel_type}")
    if image.compression_method == lcmt_image.COMPRESSION_METHOD_ZLIB:
        data = zlib.decompress(bytes(image.data))
    elif image.compression_method == lcmt_image.COMPRESSION_METHOD_NOT_COMPRESSED:
        data = bytes(image.data)
    else:
        raise MessageError(f"the {which} image's compression method"
                           f" {image.compression_method}: expected zlib or none")
    expected = image.height * image.width * channels * np.dtype(dtype).itemsize
    if len(data) != expected:
        raise MessageError(f"the {which} image holds {len(data)} bytes, expected {expected}"
                           f" for {image.width}x{image.height}")
    pixels = np.frombuffer(data, dtype=dtype).reshape(
        (image.height, image.width, channels) if channels > 1 else (image.height, image.width))
    return pixels


def camera_frame_from_message(message: lcmt_image_array) -> CameraFrame:
    """The camera frame a message holds (read-only arrays, as the camera model's)."""
    if message.num_images != 2:
        raise MessageError(f"a camera frame message holds {message.num_images} images,"
                           " expected 2 (colour, depth)")
    colour = _pixels(message.images[0], "colour", lcmt_image.PIXEL_FORMAT_RGB,
                     lcmt_image.CHANNEL_TYPE_UINT8, np.uint8, 3)
    depth = _pixels(message.images[1], "depth", lcmt_image.PIXEL_FORMAT_DEPTH,
                    lcmt_image.CHANNEL_TYPE_FLOAT32, np.float32, 1)
    if colour.shape[:2] != depth.shape:
        raise MessageError(f"colour {colour.shape[1]}x{colour.shape[0]} and depth"
                           f" {depth.shape[1]}x{depth.shape[0]} differ")
    return CameraFrame(capture_time_s=message.header.utime / 1e6,
                       index=message.header.seq, colour=colour, depth_m=depth)


def radar_frame_message(frame: RadarFrame) -> lcmt_point_cloud:
    """A radar frame as Drake's point cloud: one float64 field per value, per point."""
    message = lcmt_point_cloud()
    message.utime = to_utime(frame.capture_time_s)
    message.frame_name = f"{RADAR_FRAME_NAME}:{frame.index}"
    message.width, message.height = len(frame.points), 1
    fields = []
    for k, name in enumerate(RADAR_FIELDS):
        field = lcmt_point_cloud_field()
        field.name, field.byte_offset = name, 8 * k
        field.datatype, field.count = lcmt_point_cloud_field.FLOAT64, 1
        fields.append(field)
    message.fields, message.num_fields = fields, len(fields)
    message.flags = 0
    message.point_step = 8 * len(RADAR_FIELDS)
    message.row_step = message.point_step * message.width
    message.filler, message.filler_size = [], 0
    values = np.array([[p.x_m, p.y_m, p.z_m, p.radial_velocity_m_s, p.snr_db]
                       for p in frame.points], dtype="<f8").reshape(-1, len(RADAR_FIELDS))
    message.data = values.tobytes()
    message.data_size = len(message.data)
    return message


def radar_frame_from_message(message: lcmt_point_cloud) -> RadarFrame:
    """The radar frame a message holds (not what made each point: the device cannot say)."""
    names = tuple(f.name for f in message.fields)
    if names != RADAR_FIELDS or any(f.datatype != lcmt_point_cloud_field.FLOAT64
                                    for f in message.fields):
        raise MessageError(f"radar point fields {names}: expected {RADAR_FIELDS}, float64")
    name, _, index = message.frame_name.partition(":")
    if name != RADAR_FRAME_NAME or not index.lstrip("-").isdigit():
        raise MessageError(f"radar frame name {message.frame_name!r}: expected"
                           f" '{RADAR_FRAME_NAME}:<frame number>'")
    if len(message.data) != message.point_step * message.width * message.height:
        raise MessageError(f"radar data of {len(message.data)} bytes for"
                           f" {message.width * message.height} points")
    values = np.frombuffer(bytes(message.data), dtype="<f8").reshape(-1, len(RADAR_FIELDS))
    return RadarFrame(capture_time_s=message.utime / 1e6, index=int(index),
                      points=tuple(RadarPoint(*map(float, row)) for row in values))
