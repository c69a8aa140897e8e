"""The lab's sensors onto the catcher's channels: recorded radar bytes and camera frames
published over Drake's in-memory LCM, read back as the catcher reads them."""

import threading

import numpy as np
import pytest
from drake import lcmt_image_array, lcmt_point_cloud
from pydrake.lcm import DrakeLcm

from drake_catch.contracts import CameraFrame
from drake_catch.hardware import iwr1443
from drake_catch.hardware.messages import (
    CAMERA_CHANNEL,
    RADAR_CHANNEL,
    camera_frame_from_message,
    radar_frame_from_message,
)
from drake_catch.hardware.sensor_bridge import bridge, publish_frames
from tests.cli_runner import assert_one_line_error, run_main
from tests.radar_frames import CONFIG, simulated_frames


def received(lcm: DrakeLcm, channel: str, decode) -> list:
    got = []
    lcm.Subscribe(channel, lambda data: got.append(decode(data)))
    return got


def test_a_radar_recording_reaches_the_catcher_as_the_frames_it_holds(tmp_path):
    path = tmp_path / "throw.mmw"
    iwr1443.write_recording(path, simulated_frames(8), CONFIG)
    recorded = list(iwr1443.recorded_frames(path, CONFIG))
    lcm = DrakeLcm("memq://")
    got = received(lcm, RADAR_CHANNEL,
                   lambda data: radar_frame_from_message(lcmt_point_cloud.decode(data)))
    assert publish_frames(lcm, iwr1443.recorded_frames(path, CONFIG), time_offset_s=2.0) == 8
    lcm.HandleSubscriptions(0)
    assert [f.index for f in got] == [f.index for f in recorded]
    for frame, original in zip(got, recorded):
        assert frame.capture_time_s == pytest.approx(original.capture_time_s + 2.0, abs=1e-6)
        assert [(p.x_m, p.radial_velocity_m_s) for p in frame.points] == [
            (p.x_m, p.radial_velocity_m_s) for p in original.points]


def camera_frame(index: int) -> CameraFrame:
    rng = np.random.default_rng(index)
    return CameraFrame(capture_time_s=index / 30, index=index,
                       colour=rng.integers(0, 256, (48, 64, 3), dtype=np.uint8),
                       depth_m=rng.uniform(0.3, 6.0, (48, 64)).astype(np.float32))


class RecordingLcm:
    """Collects what is published, from any thread."""

    def __init__(self):
        self.messages, self._lock = [], threading.Lock()

    def Publish(self, channel, data, time_sec=None):  # noqa: N802 - Drake's name
        with self._lock:
            self.messages.append((channel, data))


def test_the_bridge_runs_each_source_in_its_own_thread():
    lcm = RecordingLcm()
    counts = bridge(lcm, {"camera": lambda: [camera_frame(k) for k in range(3)],
                          "radar": lambda: simulated_frames(4)})
    assert counts == {"camera": 3, "radar": 4}
    frames = [camera_frame_from_message(lcmt_image_array.decode(data))
              for channel, data in lcm.messages if channel == CAMERA_CHANNEL]
    assert [f.index for f in frames] == [0, 1, 2]
    np.testing.assert_array_equal(frames[2].colour, camera_frame(2).colour)
    np.testing.assert_array_equal(frames[2].depth_m, camera_frame(2).depth_m)


def test_a_failing_source_stops_the_bridge_and_is_raised():
    def broken():
        yield camera_frame(0)
        raise iwr1443.RadarSourceError("/dev/ttyACM1: the port went away")

    with pytest.raises(iwr1443.RadarSourceError, match="went away"):
        bridge(RecordingLcm(), {"radar": broken})


def test_the_sensors_command_names_a_missing_recording_and_a_missing_source(tmp_path):
    assert_one_line_error(run_main("sensors", "--radar", str(tmp_path / "x.mmw")),
                          "x.mmw: no such recording")
    assert_one_line_error(run_main("sensors", "--camera", str(tmp_path / "x.db3")),
                          "x.db3: no such recording")
    assert_one_line_error(run_main("sensors"), "give --camera, --radar or both")
