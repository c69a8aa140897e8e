"""Recorded sensor streams: simulated D435 frames through a librealsense recording and
back, the radar's frames through TI's packets and back, both served on the sensor
models' ports to the paper's localisers, which must find what they found live."""

import dataclasses
import math

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from drake_catch.contracts import CameraFrame, Detection, NoFrame
from drake_catch.hardware.replay import CameraReplay, RadarReplay
from drake_catch.hardware.ti_mmwave import MmwCodec, MmwStreamParser
from drake_catch.perception.colour_filter import ColourFilterLocalizer
from drake_catch.perception.radar_filter import RadarFilter
from drake_catch.scenario import DepthCameraConfig, PerceptionConfig, RadarConfig
from tests.radar_frames import simulated_frames
from tests.sensor_rig import make_camera_rig

CAMERA = DepthCameraConfig()
# Piglet in view at three places in the camera's frame (x right, y down, z ahead) [m].
PLACES_C = [(0.1, -0.2, 3.0), (-0.3, 0.1, 2.2), (0.2, 0.3, 4.5)]


@pytest.fixture(scope="module")
def simulated():
    """Three rendered frames of Piglet, 1/30 s apart, and the colour filter's detections."""
    rig = make_camera_rig()
    frames, detections = [], []
    for k, place in enumerate(PLACES_C):
        detection, frame = rig.detect(rig.X_PC @ np.array(place), seed=k)
        assert isinstance(detection, Detection)
        frames.append(dataclasses.replace(frame, capture_time_s=0.5 + k / 30, index=15 + k))
        detections.append(detection)
    return rig, frames, detections


def test_the_camera_replay_delivers_each_frame_after_its_latency(simulated):
    _, frames, _ = simulated
    replay = CameraReplay(frames, latency_s=0.03)
    context = replay.CreateDefaultContext()
    port = replay.GetOutputPort("frame")
    for t, expected in ((0.0, None), (0.529, None), (0.53, 0), (0.5633, 0), (0.5634, 1),
                        (2.0, 2)):
        context.SetTime(t)
        value = port.Eval(context)
        if expected is None:
            assert isinstance(value, NoFrame), t
        else:
            assert value is frames[expected], t


def test_the_radar_replay_serves_frames_from_their_capture_on():
    frames = simulated_frames(4)
    replay = RadarReplay(frames)
    context = replay.CreateDefaultContext()
    context.SetTime(0.0)
    assert replay.GetOutputPort("radar_frame").Eval(context) is frames[0]
    context.SetTime(frames[2].capture_time_s)
    assert replay.GetOutputPort("radar_frame").Eval(context) is frames[2]
    context.SetTime(-1.0)
    assert replay.GetOutputPort("radar_frame").Eval(context).index == -1


def test_replayed_radar_packets_give_the_radar_filter_the_same_target():
    # The radar model's frames -> TI's UART bytes -> parser -> frames -> the paper's
    # radar filter, against the filter on the frames themselves.
    codec, parser = MmwCodec(RadarConfig()), MmwStreamParser()
    frames = simulated_frames(10)
    packets = parser.feed(b"".join(codec.encode(f) for f in frames))
    replayed = [codec.frame(p, f.capture_time_s) for p, f in zip(packets, frames)]
    radar_filter = RadarFilter(RadarConfig(), RigidTransform())
    found = 0
    for live, again in zip(frames, replayed):
        a, b = radar_filter.locate(live), radar_filter.locate(again)
        assert type(a) is type(b)
        if isinstance(a, Detection):
            found += 1
            assert math.dist(a.position_m, b.position_m) < 0.004  # 2^-8 m per axis
            assert a.radial_velocity.value_m_s == pytest.approx(
                b.radial_velocity.value_m_s, abs=1e-12)
    assert found >= 5


def run_colour_filter_on(replay_frames, latency_s, X_PC):
    """The colour filter behind a camera replay, in a diagram; its detections by frame."""
    builder = DiagramBuilder()
    replay = builder.AddSystem(CameraReplay(replay_frames, latency_s))
    localizer = builder.AddSystem(ColourFilterLocalizer(PerceptionConfig(), CAMERA, X_PC))
    builder.Connect(replay.GetOutputPort("frame"), localizer.GetInputPort("frame"))
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = localizer.GetMyContextFromRoot(simulator.get_context())
    found = []
    for frame in replay_frames:
        simulator.AdvanceTo(frame.capture_time_s + latency_s)
        found.append(localizer.locate(localizer.GetInputPort("frame").Eval(context)))
    return found


def test_the_colour_filter_finds_the_same_piglet_in_replayed_frames(simulated):
    rig, frames, detections = simulated
    found = run_colour_filter_on(frames, 0.03, rig.X_PC)
    for live, again in zip(detections, found):
        assert isinstance(again, Detection)
        assert again.position_m == pytest.approx(live.position_m, abs=1e-9)


@pytest.mark.needs("realsense")
def test_a_recording_gives_back_the_frames_to_the_d435s_depth_unit(simulated, tmp_path):
    from drake_catch.hardware.realsense import DEPTH_UNIT_M, RealSenseReader, write_recording

    rig, frames, detections = simulated
    path = tmp_path / "throw.db3"
    assert write_recording(path, frames, CAMERA) == 3
    assert sorted(p.name for p in tmp_path.iterdir()) == ["throw.db3"]
    reader = RealSenseReader(CAMERA, path)
    assert (reader.intrinsics.fx, reader.intrinsics.ppx) == (CAMERA.focal_px, CAMERA.cx_px)
    back = list(reader.frames())
    # librealsense's playback may lose the first frame (RealSenseReader.frames).
    assert [f.index for f in back] in ([15, 16, 17], [16, 17])
    for mine, theirs in zip(frames[3 - len(back):], back):
        assert theirs.capture_time_s == pytest.approx(mine.capture_time_s, abs=1e-9)
        assert np.array_equal(theirs.colour, mine.colour)
        valid = mine.depth_m > 0
        assert np.array_equal(theirs.depth_m > 0, valid)
        assert np.abs(theirs.depth_m[valid] - mine.depth_m[valid]).max() <= (
            DEPTH_UNIT_M / 2 + 1e-6)
    # The colour filter on the replayed frames, through the same diagram as live ones:
    # the depth's millimetre steps move its median by at most a millimetre or so.
    for live, again in zip(detections[3 - len(back):],
                           run_colour_filter_on(back, 0.03, rig.X_PC)):
        assert isinstance(again, Detection)
        assert math.dist(again.position_m, live.position_m) < 0.002


@pytest.mark.needs("realsense")
def test_a_longer_recording_comes_back_frame_by_frame_colour_with_its_own_depth(tmp_path):
    from drake_catch.hardware.realsense import RealSenseReader, write_recording

    rng = np.random.default_rng(3)
    frames = [CameraFrame(0.1 + k / 30, k, rng.integers(0, 256, (CAMERA.height, CAMERA.width, 3),
                                                         dtype=np.uint8),
                          rng.uniform(0.5, 5.0, (CAMERA.height, CAMERA.width)).astype(np.float32))
              for k in range(20)]
    write_recording(tmp_path / "long.db3", frames, CAMERA)
    back = list(RealSenseReader(CAMERA, tmp_path / "long.db3").frames())
    # librealsense's playback may lose the first frame; never a later one, none twice.
    assert [f.index for f in back] in (list(range(20)), list(range(1, 20)))
    for frame in back:
        assert np.array_equal(frame.colour, frames[frame.index].colour), frame.index


@pytest.mark.needs("realsense")
def test_a_recording_and_a_camera_that_do_not_fit_are_refused(simulated, tmp_path):
    from drake_catch.hardware.realsense import RealSenseError, RealSenseReader, write_recording

    _, frames, _ = simulated
    with pytest.raises(RealSenseError, match="ends in .db3"):
        write_recording(tmp_path / "throw.bag", frames, CAMERA)
    with pytest.raises(RealSenseError, match="no such recording"):
        RealSenseReader(CAMERA, tmp_path / "missing.db3")
    path = tmp_path / "throw.db3"
    write_recording(path, frames, CAMERA)
    other = dataclasses.replace(CAMERA, focal_px=640.0)
    with pytest.raises(RealSenseError, match="the scenario's camera.focal_px is 640"):
        RealSenseReader(other, path)
    small = CameraFrame(0.0, 0, np.zeros((10, 10, 3), np.uint8), np.zeros((10, 10), np.float32))
    with pytest.raises(RealSenseError, match="expected the camera's"):
        write_recording(tmp_path / "small.db3", [small], CAMERA)


def test_without_pyrealsense2_the_error_says_what_to_install(monkeypatch):
    import builtins

    from drake_catch.hardware import realsense

    real_import = builtins.__import__

    def no_realsense(name, *args, **kwargs):
        if name == "pyrealsense2":
            raise ImportError("no pyrealsense2")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_realsense)
    with pytest.raises(realsense.RealSenseError, match=r"pip install 'drake-catch\[realsense\]'"):
        realsense.RealSenseReader(CAMERA, None)
