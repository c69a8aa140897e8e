"""The station-catcher protocol beyond the robot's and sensors' own messages.

A throw is framed by `lcmt_header` messages on THROW_CHANNEL (`frame_name` "start" with
the throw's seed in `seq`, "end" when the judge has decided, "stop" to end the
catcher). Every control tick the catcher answers the station's `lcmt_panda_status` with
its interception estimate on INTERCEPT_CHANNEL (`lcmt_scope`, stamped with the status's
`utime`): the judge scores it, and the station knows the tick is done even in a dry run,
when no command is sent.
"""

from __future__ import annotations

from drake import lcmt_header, lcmt_image_array, lcmt_scope

from drake_catch.contracts import (
    CameraFrame,
    InterceptEstimate,
    InterceptPortValue,
    NoEstimate,
    NoFrame,
    OutOfViewFrame,
)
from drake_catch.hardware.messages import (
    CAMERA_CHANNEL,
    RADAR_CHANNEL,
    MessageError,
    camera_frame_from_message,
    camera_frame_message,
    to_utime,
)

THROW_CHANNEL = "DRAKE_CATCH_THROW"
INTERCEPT_CHANNEL = "DRAKE_CATCH_INTERCEPT"
SIDE_CAMERA_CHANNEL = "DRAKE_CATCH_D435_SIDE"
# The sensor streams a cell may have, and the channel of each.
STREAM_CHANNELS = {"camera": CAMERA_CHANNEL, "side_camera": SIDE_CAMERA_CHANNEL,
                   "radar": RADAR_CHANNEL}
OUT_OF_VIEW = "out_of_view"
_NO_VELOCITY = 0.0
_WITH_VELOCITY = 1.0


def throw_message(kind: str, seed: int = 0) -> lcmt_header:
    """A throw's start (with its seed), its end, or the catcher's stop."""
    if kind not in ("start", "end", "stop"):
        raise ValueError(f"throw message kind {kind!r}: expected start, end or stop")
    message = lcmt_header()
    message.utime, message.seq, message.frame_name = 0, int(seed), kind
    return message


def intercept_message(utime: int, estimate: InterceptPortValue) -> lcmt_scope:
    """An estimate as nine numbers (none for NoEstimate), stamped with the tick's utime."""
    message = lcmt_scope()
    message.utime = utime
    if isinstance(estimate, InterceptEstimate):
        velocity = estimate.velocity_m_s
        message.value = [estimate.computed_time_s, estimate.available_time_s,
                         *estimate.point_m, estimate.arrival_time_s,
                         _NO_VELOCITY if velocity is None else _WITH_VELOCITY,
                         *(velocity or (0.0, 0.0, 0.0))]
    else:
        message.value = []
    message.size = len(message.value)
    return message


def intercept_from_message(message: lcmt_scope, predictor: str) -> InterceptPortValue:
    """The estimate a message holds; `predictor` names it (both ends read one scenario)."""
    if message.size == 0:
        return NoEstimate("none from the catcher yet")
    if message.size != 9:
        raise MessageError(f"an intercept message holds {message.size} values, expected 0 or 9")
    computed, available, x, y, arrival, has_velocity, *velocity = message.value
    return InterceptEstimate(
        predictor=predictor, computed_time_s=computed, available_time_s=available,
        point_m=(x, y), arrival_time_s=arrival,
        velocity_m_s=tuple(velocity) if has_velocity == _WITH_VELOCITY else None)


def frame_message(frame: CameraFrame | OutOfViewFrame) -> lcmt_image_array:
    """A camera frame, or a frame the camera model did not render (no images)."""
    if isinstance(frame, CameraFrame):
        return camera_frame_message(frame)
    message = lcmt_image_array()
    message.header = lcmt_header()
    message.header.utime, message.header.seq = to_utime(frame.capture_time_s), frame.index
    message.header.frame_name = OUT_OF_VIEW
    message.images, message.num_images = [], 0
    return message


def frame_from_message(message: lcmt_image_array) -> CameraFrame | OutOfViewFrame:
    if message.num_images == 0 and message.header.frame_name == OUT_OF_VIEW:
        return OutOfViewFrame(capture_time_s=message.header.utime / 1e6,
                              index=message.header.seq)
    return camera_frame_from_message(message)


def is_new_frame(frame, last) -> bool:
    """Whether a sensor's output is a frame not yet sent (NoFrame never is)."""
    if isinstance(frame, NoFrame) or getattr(frame, "index", -1) < 0:
        return False
    return last is None or (frame.index, frame.capture_time_s) != (
        last.index, last.capture_time_s) or type(frame) is not type(last)

