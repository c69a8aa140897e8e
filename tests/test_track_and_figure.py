"""TrackCollector, the thrower figure, and the camera's capture latency."""

import numpy as np
import pytest
from pydrake.geometry import SceneGraph
from pydrake.systems.analysis import Simulator

from drake_catch.contracts import Detection, NoDetection, Sensor, Track
from drake_catch.perception.track import TrackCollector, insert_in_time_order
from drake_catch.scenario import DepthCameraConfig, PerceptionConfig
from drake_catch.world.thrower_figure import (
    ARM_LENGTH_M,
    FOLLOW_THROUGH_S,
    PULL_BACK_S,
    ReleaseState,
    ThrowerFigure,
    arm_kinematics,
)
from tests.sensor_rig import make_camera_rig


def _detection(t, sensor=Sensor.CAMERA, x=0.0):
    return Detection(t, (x, 1.0, 3.0), sensor)


def test_detections_are_kept_in_capture_order():
    track = Track()
    for t in (0.10, 0.30, 0.20, 0.20):
        track = insert_in_time_order(track, _detection(t))
    assert [d.capture_time_s for d in track.detections] == [0.10, 0.20, 0.20, 0.30]


def test_collector_appends_new_detections_once_and_restarts_after_a_gap():
    collector = TrackCollector([Sensor.CAMERA, Sensor.RADAR], PerceptionConfig())
    simulator = Simulator(collector)
    context = simulator.get_mutable_context()
    camera = collector.GetInputPort("camera_detection")
    radar = collector.GetInputPort("radar_detection")
    camera.FixValue(context, NoDetection(0.0, Sensor.CAMERA))
    radar.FixValue(context, _detection(0.0, Sensor.RADAR))
    simulator.AdvanceTo(0.02)  # the same radar detection is seen at every tick
    camera.FixValue(context, _detection(0.01))  # late camera frame, captured earlier
    radar.FixValue(context, _detection(0.033, Sensor.RADAR))
    simulator.AdvanceTo(0.05)
    track = collector.GetOutputPort("track").Eval(context)
    assert [(d.sensor, d.capture_time_s) for d in track.detections] == [
        (Sensor.RADAR, 0.0), (Sensor.CAMERA, 0.01), (Sensor.RADAR, 0.033)]
    radar.FixValue(context, _detection(1.0, Sensor.RADAR))  # 0.97 s later: a new throw
    simulator.AdvanceTo(1.01)
    tracks = collector.all_tracks(context)
    assert len(tracks) == 2 and len(tracks[0].detections) == 3
    assert [d.capture_time_s for d in tracks[1].detections] == [1.0]


RELEASE = ReleaseState((0.05, -0.05, 6.3), (0.1, 6.5, -7.0))


def test_hand_releases_with_the_launch_velocity_then_recedes():
    shoulder, axis, direction, rate = arm_kinematics(RELEASE, 0.0)
    hand = shoulder + ARM_LENGTH_M * direction
    assert np.allclose(hand, RELEASE.position_m, atol=1e-9)
    assert np.allclose(rate * np.cross(axis, ARM_LENGTH_M * direction), RELEASE.velocity_m_s,
                       atol=1e-9)
    # During the pull-back the hand moves away from the robot (+Z), then rests hanging.
    s, a, d, w = arm_kinematics(RELEASE, FOLLOW_THROUGH_S + PULL_BACK_S / 2)
    assert (w * np.cross(a, ARM_LENGTH_M * d))[2] > 0.5
    s, a, d, w = arm_kinematics(RELEASE, 2.0)
    assert w == 0.0 and d[1] < -0.99


def test_figure_outputs_poses_and_reflectors():
    scene_graph = SceneGraph()
    figure = ThrowerFigure(scene_graph)
    context = figure.CreateDefaultContext()
    figure.set_release(context, RELEASE)
    poses = figure.GetOutputPort("geometry_pose").Eval(context)
    assert poses.size() == 2
    reflectors = figure.GetOutputPort("reflectors").Eval(context)
    assert len(reflectors) == 3  # torso, elbow, hand
    assert np.allclose(reflectors[0].velocity_W, 0.0)
    assert np.linalg.norm(reflectors[2].velocity_W) == pytest.approx(
        np.linalg.norm(RELEASE.velocity_m_s))


def test_camera_frames_arrive_after_the_capture_latency():
    rig = make_camera_rig(DepthCameraConfig(), latency=True)  # 30 ms by default
    context = rig.simulator.get_mutable_context()
    rig.simulator.Initialize()
    rig.simulator.AdvanceTo(0.02)
    assert type(rig.camera.GetOutputPort("frame").Eval(
        rig.camera.GetMyContextFromRoot(context))).__name__ == "NoFrame"
    rig.simulator.AdvanceTo(0.031)
    frame = rig.camera.GetOutputPort("frame").Eval(rig.camera.GetMyContextFromRoot(context))
    assert frame.capture_time_s == 0.0 and frame.index == 0
