"""A lab's recordings: its throws as tracks, its surveyed stations as the camera's pose.

Each throw is one librealsense recording (`.db3`, colour and depth, as
`hardware.realsense` writes and a D435 records). Its frames are served by
`hardware.replay.CameraReplay` on the camera model's port, after the scenario's capture
latency, to the same localiser and track collector the cell uses, through the camera's
believed pose; the throw's track is the longest one. Times count from each recording's
first frame: a flight's fit needs only the times within it.

The camera's calibration reads one recording per surveyed station (Piglet on a stand,
as `lab.calibration` simulates it) and a `stations.csv` of their surveyed points.
"""

from __future__ import annotations

import copy
import csv
from pathlib import Path

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from drake_catch.contracts import CameraFrame, Detection, SensorOutputs, Track
from drake_catch.hardware.realsense import RealSenseReader
from drake_catch.hardware.replay import CameraReplay
from drake_catch.lab.calibration import CameraCalibration, camera_point, fit_camera_pose
from drake_catch.perception.cell_perception import add_perception
from drake_catch.perception.colour_filter import ColourFilterLocalizer
from drake_catch.scenario import Scenario, ScenarioError
from drake_catch.world.mounting import believed_pose, camera_mount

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


STATIONS_FILE = "stations.csv"
STATION_COLUMNS = ("station", "x_m", "y_m", "z_m")


def read_stations(folder: Path) -> list[tuple[str, np.ndarray]]:
    """The surveyed stations (name, paper-frame point) of `folder`/stations.csv."""
    path = Path(folder) / STATIONS_FILE
    if not path.is_file():
        raise ScenarioError(f"{path}: no such file (columns {', '.join(STATION_COLUMNS)}:"
                            " each station's name and surveyed point, paper frame, m)")
    with path.open(newline="", encoding="utf-8") as stream:
        reader = csv.DictReader(stream)
        if tuple(reader.fieldnames or ()) != STATION_COLUMNS:
            raise ScenarioError(f"{path}: columns {reader.fieldnames}, expected "
                                f"{', '.join(STATION_COLUMNS)}")
        stations = []
        for line, row in enumerate(reader, start=2):
            try:
                point = np.array([float(row[key]) for key in STATION_COLUMNS[1:]])
            except (TypeError, ValueError):
                raise ScenarioError(f"{path}:{line}: a station's x_m, y_m, z_m must be "
                                    f"numbers, got {row}") from None
            if not (Path(folder) / f"{row['station']}.db3").is_file():
                raise ScenarioError(f"{path}:{line}: no recording {row['station']}.db3 for "
                                    f"station {row['station']!r}")
            stations.append((row["station"], point))
    return stations


def calibrate_camera_from_recordings(scenario: Scenario, folder: Path) -> CameraCalibration:
    """The camera's pose from recordings of Piglet on a stand at surveyed stations.

    Each station's frames go through the colour filter and the scenario's believed pose;
    their mean toy centre, in the camera frame, is paired with the station's surveyed
    point. The error returned is the fitted pose against the scenario's nominal mount:
    the `camera.calibration_error` under which perception uses the fitted pose.
    """
    camera = scenario.camera
    X_PC_mount = camera_mount(camera)
    X_PC_believed = believed_pose(X_PC_mount, camera.calibration_error)
    localizer = ColourFilterLocalizer(scenario.perception, camera, X_PC_believed)
    offset = scenario.predictor.ekf.camera_surface_offset_m
    stations = read_stations(folder)
    measured, surveyed = [], []
    for name, point in stations:
        points = [camera_point(detection, X_PC_believed, offset) for detection in (
            localizer.locate(frame) for frame in RealSenseReader(
                camera, Path(folder) / f"{name}.db3", time_origin_s=None).frames())
            if isinstance(detection, Detection)]
        if points:
            measured.append(np.mean(points, axis=0))
            surveyed.append(point)
    try:
        return fit_camera_pose(measured, surveyed, X_PC_mount, len(stations))
    except ValueError as error:
        raise ScenarioError(f"{folder}: {error}") from None
