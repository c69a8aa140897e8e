"""A lab's sensors on the catcher's LCM channels: a D435 and an IWR1443, live or recorded.

Each frame goes out as the station's would (`messages`: `lcmt_image_array` on
`DRAKE_CATCH_D435`, `lcmt_point_cloud` on `DRAKE_CATCH_IWR1443`), stamped with its
capture time plus `time_offset_s`. A catcher in real time counts every stream from the
driver's first status, so the stamps must be in the driver's clock: a live D435 stamps
in librealsense's global time (the host's clock), the radar's frames are stamped on
arrival by the `clock` given to `iwr1443.serial_frames` (`time.time` for the host's).
"""

from __future__ import annotations

import dataclasses
import threading
from collections.abc import Callable, Iterable

from pydrake.lcm import DrakeLcmInterface

from drake_catch.contracts import CameraFrame, RadarFrame
from drake_catch.hardware.messages import (
    CAMERA_CHANNEL,
    RADAR_CHANNEL,
    camera_frame_message,
    radar_frame_message,
)


def publish_frames(lcm: DrakeLcmInterface, frames: Iterable[CameraFrame | RadarFrame],
                   time_offset_s: float = 0.0,
                   channel: str | None = None, stop: threading.Event | None = None) -> int:
    """Publishes each frame as it comes (camera or radar); how many went out."""
    sent = 0
    for frame in frames:
        if stop is not None and stop.is_set():
            break
        shifted = dataclasses.replace(frame, capture_time_s=frame.capture_time_s + time_offset_s)
        if isinstance(frame, CameraFrame):
            message, default = camera_frame_message(shifted), CAMERA_CHANNEL
        else:
            message, default = radar_frame_message(shifted), RADAR_CHANNEL
        lcm.Publish(channel or default, message.encode())
        sent += 1
    return sent


def bridge(lcm: DrakeLcmInterface, sources: dict[str, Callable[[], Iterable]],
           time_offset_s: float = 0.0) -> dict[str, int]:
    """Each source (a name and a function that opens its frames) in its own thread.

    Returns how many frames each published; an error in one source stops the others
    and is raised here.
    """
    stop, errors, counts = threading.Event(), [], {}

    def run(name: str, open_frames: Callable[[], Iterable]) -> None:
        try:
            counts[name] = publish_frames(lcm, open_frames(), time_offset_s, stop=stop)
        except Exception as error:  # noqa: BLE001 - raised again in the caller
            errors.append(error)
            stop.set()

    threads = [threading.Thread(target=run, args=item, daemon=True) for item in sources.items()]
    for thread in threads:
        thread.start()
    while any(thread.is_alive() for thread in threads):
        for thread in threads:
            thread.join(0.2)  # short joins: Ctrl-C still reaches this thread
    if errors:
        raise errors[0]
    return counts
