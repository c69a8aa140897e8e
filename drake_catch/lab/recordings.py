"""A lab's recordings: its throws as tracks, its surveyed stations as the camera's pose.

Each throw is one librealsense recording (`.db3`, colour and depth, as
`hardware.realsense` writes and a D435 records). Its frames are served by
`hardware.replay.CameraReplay` on the camera model's port, after the scenario's capture
latency, to the same localiser and track collector the cell uses, through the camera's
believed pose; the throw's track is the longest one. Times count from each recording's
first frame: a flight's fit needs only the times within it.

The camera's calibration reads one recording per surveyed station (Piglet on a stand,
as `lab.calibration` simulates it) and a `stations.csv` of their surveyed points; the
radar's reads an LCM log of throws (the sensors' bridge's channels, one clock for both).
"""

from __future__ import annotations

import copy
import csv
from pathlib import Path

import numpy as np
from drake import lcmt_image_array, lcmt_point_cloud
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from drake_catch.contracts import CameraFrame, Detection, RadarFrame, SensorOutputs, Track
from drake_catch.hardware.messages import (
    CAMERA_CHANNEL,
    RADAR_CHANNEL,
    camera_frame_from_message,
    radar_frame_from_message,
    rebase_utime,
)
from drake_catch.hardware.realsense import RealSenseReader
from drake_catch.hardware.replay import CameraReplay, RadarReplay
from drake_catch.lab.calibration import (
    CameraCalibration,
    RadarCalibration,
    camera_point,
    fit_camera_pose,
    fit_radar_from_tracks,
)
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


def tracks_from_frames(scenario: Scenario, frames: list[CameraFrame],
                       radar_frames: list[RadarFrame] = ()) -> tuple[Track, ...]:
    """Every track the colour filter (and the radar filter, given radar frames) makes."""
    perception_scenario = copy.deepcopy(scenario)
    perception_scenario.perception.localizer = "colour"
    perception_scenario.perception.radar = bool(radar_frames)
    perception_scenario.perception.side_camera = False
    camera = scenario.camera
    builder = DiagramBuilder()
    replay = builder.AddNamedSystem("camera_replay", CameraReplay(
        frames, latency_s=camera.delivery_latency_s))
    radar = (builder.AddNamedSystem("radar_replay", RadarReplay(radar_frames))
             if radar_frames else None)
    collector = add_perception(builder, SensorOutputs(
        camera_frame=replay.GetOutputPort("frame"), side_camera_frame=None,
        radar_frame=None if radar is None else radar.GetOutputPort("radar_frame")),
        perception_scenario)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    end_s = max((f.capture_time_s for f in [*frames, *radar_frames]), default=0.0)
    simulator.AdvanceTo(end_s + camera.delivery_latency_s + _SETTLE_S)
    return collector.all_tracks(collector.GetMyContextFromRoot(simulator.get_context()))


def track_from_frames(scenario: Scenario, frames: list[CameraFrame]) -> Track:
    """The colour filter's track of one throw's camera frames (the longest track)."""
    return max(tracks_from_frames(scenario, frames), key=lambda track: len(track.detections))


def frames_from_lcm_log(path: Path) -> tuple[list[CameraFrame], list[RadarFrame]]:
    """The camera and radar frames an LCM log holds (as `lcm-logger` writes one).

    The log of `drake-catch sensors`' channels: both streams in one clock, counted here
    from the first frame's stamp.
    """
    try:
        import lcm  # noqa: PLC0415 - the lcmlog extra, only for a log
    except ImportError as error:
        raise ScenarioError("reading an LCM log needs the lcm package: pip install "
                            "'drake-catch[lcmlog]'") from error
    path = Path(path)
    if not path.is_file():
        raise ScenarioError(f"{path}: no such LCM log")
    messages = []
    try:
        for event in lcm.EventLog(str(path), "r"):
            if event.channel == CAMERA_CHANNEL:
                messages.append(("camera", lcmt_image_array.decode(event.data)))
            elif event.channel == RADAR_CHANNEL:
                messages.append(("radar", lcmt_point_cloud.decode(event.data)))
    except (OSError, ValueError) as error:
        raise ScenarioError(f"{path}: not an LCM log of the sensors' channels ({error})"
                            ) from None
    if not messages:
        raise ScenarioError(f"{path}: no {CAMERA_CHANNEL} or {RADAR_CHANNEL} messages in it")
    origin = min(m.header.utime if kind == "camera" else m.utime for kind, m in messages)
    camera_frames, radar_frames = [], []
    for kind, message in messages:
        rebase_utime(message, origin)
        if kind == "camera":
            camera_frames.append(camera_frame_from_message(message))
        else:
            radar_frames.append(radar_frame_from_message(message))
    return camera_frames, radar_frames


def calibrate_radar_from_log(scenario: Scenario, path: Path,
                             min_detections: int = 10) -> RadarCalibration:
    """The radar's pose against the camera from a lab's log of thrown throws.

    The throws are the tracks the camera and radar filters make of the whole log; the
    camera's calibration is the reference, so calibrate it first.
    """
    camera_frames, radar_frames = frames_from_lcm_log(path)
    tracks = [track for track in tracks_from_frames(scenario, camera_frames, radar_frames)
              if len(track.detections) >= min_detections]
    try:
        return fit_radar_from_tracks(scenario, tracks)
    except ValueError as error:
        raise ScenarioError(f"{path}: {error}") from None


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
