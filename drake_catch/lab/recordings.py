"""A lab's recorded throws as tracks: the colour filter on replayed D435 recordings.

Each throw is one librealsense recording (`.db3`, colour and depth, as
`hardware.realsense` writes and a D435 records). Its frames are served by
`hardware.replay.CameraReplay` on the camera model's port, after the scenario's capture
latency, to the same localiser and track collector the cell uses, through the camera's
believed pose; the throw's track is the longest one. Times count from each recording's
first frame: a flight's fit needs only the times within it.
"""

from __future__ import annotations

import copy
from pathlib import Path

from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from drake_catch.contracts import CameraFrame, SensorOutputs, Track
from drake_catch.hardware.realsense import RealSenseReader
from drake_catch.hardware.replay import CameraReplay
from drake_catch.perception.cell_perception import add_perception
from drake_catch.scenario import Scenario, ScenarioError

# After the last frame, the track collector's last look [s].
_SETTLE_S = 0.1


def recording_paths(folder: Path) -> list[Path]:
    """The throws' recordings in a folder (`*.db3`, by name); ScenarioError if none."""
    folder = Path(folder)
    if not folder.is_dir():
        raise ScenarioError(f"{folder}: no such folder of recordings")
    paths = sorted(folder.glob("*.db3"))
    if not paths:
        raise ScenarioError(f"{folder}: no recordings (*.db3) in it")
    return paths


def track_from_frames(scenario: Scenario, frames: list[CameraFrame]) -> Track:
    """The colour filter's track of one throw's camera frames (the longest track)."""
    perception_scenario = copy.deepcopy(scenario)
    perception_scenario.perception.localizer = "colour"
    perception_scenario.perception.radar = False
    perception_scenario.perception.side_camera = False
    camera = scenario.camera
    builder = DiagramBuilder()
    replay = builder.AddNamedSystem("camera_replay", CameraReplay(
        frames, latency_s=camera.capture_latency_s if camera.latency else 0.0))
    collector = add_perception(builder, SensorOutputs(
        camera_frame=replay.GetOutputPort("frame"), side_camera_frame=None,
        radar_frame=None), perception_scenario)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    end_s = max((f.capture_time_s for f in frames), default=0.0)
    simulator.AdvanceTo(end_s + camera.capture_latency_s + _SETTLE_S)
    tracks = collector.all_tracks(collector.GetMyContextFromRoot(simulator.get_context()))
    return max(tracks, key=lambda track: len(track.detections))


def recorded_tracks(scenario: Scenario, folder: Path) -> list[Track]:
    """The track of every recording in `folder`, each from its own first frame."""
    return [track_from_frames(scenario, list(RealSenseReader(
        scenario.camera, path, time_origin_s=None).frames()))
        for path in recording_paths(folder)]
