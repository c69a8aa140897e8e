"""The cell's perception step: the localisers on the sensors, and the track they feed.

The camera's localiser is the registry's entry for `perception.localizer`; the side
camera has the colour filter, the radar its filter. Each publishes time-stamped
detections in the paper frame, seen through the sensor's believed pose, into the
TrackCollector, whose `track` output the predictor reads.
"""

from __future__ import annotations

from pathlib import Path

from pydrake.systems.framework import DiagramBuilder

from drake_catch.contracts import Sensor, SensorOutputs
from drake_catch.perception.colour_filter import ColourFilterLocalizer
from drake_catch.perception.frame_writer import FrameWriter
from drake_catch.perception.radar_filter import RadarFilter
from drake_catch.perception.track import TrackCollector
from drake_catch.registry import LOCALIZERS
from drake_catch.scenario import Scenario, resolve_localizer
from drake_catch.world.mounting import believed_pose, camera_mount, radar_pose_in_paper


def add_perception(builder: DiagramBuilder, sensors: SensorOutputs, scenario: Scenario,
                   frames_dir: Path | None = None) -> TrackCollector | None:
    """Localisers for each sensor present, and the track (None: no sensor, no track)."""
    detection_ports = []
    if sensors.camera_frame is not None:
        localizer = resolve_localizer(scenario)
        entry = LOCALIZERS[localizer]
        X_PC_believed = believed_pose(camera_mount(scenario.camera),
                                      scenario.camera.calibration_error)
        camera_localizer = builder.AddNamedSystem(entry.system_name, entry.build(
            scenario.perception, scenario.camera, X_PC_believed))
        builder.Connect(sensors.camera_frame,
                        camera_localizer.GetInputPort("frame"))
        detection_ports.append((Sensor.CAMERA, camera_localizer.GetOutputPort("detection")))
        if frames_dir is not None and localizer == "colour":
            writer = builder.AddNamedSystem("frame_writer", FrameWriter(
                frames_dir, scenario.camera, camera_localizer))
            builder.Connect(sensors.camera_frame, writer.GetInputPort("frame"))
    if sensors.side_camera_frame is not None:
        side = scenario.side_camera
        side_filter = builder.AddNamedSystem("side_colour_filter", ColourFilterLocalizer(
            scenario.perception, side, believed_pose(camera_mount(side), side.calibration_error),
            sensor=Sensor.SIDE_CAMERA))
        builder.Connect(sensors.side_camera_frame,
                        side_filter.GetInputPort("frame"))
        detection_ports.append((Sensor.SIDE_CAMERA, side_filter.GetOutputPort("detection")))
    if sensors.radar_frame is not None:
        X_PR = radar_pose_in_paper(scenario.radar.position_m, scenario.radar.pitch_deg)
        radar_filter = builder.AddNamedSystem("radar_filter", RadarFilter(
            scenario.radar, believed_pose(X_PR, scenario.radar.calibration_error)))
        builder.Connect(sensors.radar_frame,
                        radar_filter.GetInputPort("radar_frame"))
        detection_ports.append((Sensor.RADAR, radar_filter.GetOutputPort("detection")))
    if not detection_ports:
        return None
    track = builder.AddNamedSystem("track", TrackCollector(
        [sensor for sensor, _ in detection_ports], scenario.perception))
    for sensor, port in detection_ports:
        builder.Connect(port, track.GetInputPort(f"{sensor.value}_detection"))
    return track
