"""The cell's sensors step: the D435 (and the optional side camera) and the IWR1443.

Each camera is Drake's RgbdSensor on the world's render scene followed by the D435's
CameraModel; the radar reads the plant's kinematics and the thrower's reflectors. The
localisers that read them are the perception step's.
"""

from __future__ import annotations

from dataclasses import dataclass

from pydrake.systems.framework import DiagramBuilder

from drake_catch.contracts import SensorOutputs
from drake_catch.frames import X_WP
from drake_catch.registry import LOCALIZERS
from drake_catch.scenario import DepthCameraConfig, Scenario, ScenarioError, resolve_localizer
from drake_catch.scenario.objects import OBJECTS
from drake_catch.sensors.camera import add_rgbd_sensor
from drake_catch.sensors.camera_model import CameraModel
from drake_catch.sensors.radar import RadarModel
from drake_catch.world.cell_world import CellWorld
from drake_catch.world.mounting import camera_mount, radar_pose_in_paper


@dataclass
class CellSensors:
    """The sensor models whose outputs the localisers read (None: not in this cell)."""

    camera: CameraModel | None = None
    side_camera: CameraModel | None = None
    radar: RadarModel | None = None

    def outputs(self) -> SensorOutputs:
        """Their output ports, for the perception step."""
        def port(system, name):
            return None if system is None else system.GetOutputPort(name)
        return SensorOutputs(camera_frame=port(self.camera, "frame"),
                             side_camera_frame=port(self.side_camera, "frame"),
                             radar_frame=port(self.radar, "radar_frame"))


def add_sensors(builder: DiagramBuilder, world: CellWorld, scenario: Scenario,
                writes_frames: bool = False) -> CellSensors:
    """The sensors the scenario's localiser needs: cameras on the render scene, radar."""
    localizer = resolve_localizer(scenario)
    sensors = CellSensors()
    if world.render is not None:
        # A learned localiser (which must tell that the toy is absent) and the frame
        # writer see every frame; the colour filter only those that may show it.
        sensors.camera = add_camera(
            builder, world, scenario.camera, "",
            render_every_frame=(scenario.camera.render_every_frame
                                or LOCALIZERS[localizer].sees_every_frame or writes_frames))
        if scenario.perception.side_camera:
            if localizer != "colour":
                raise ScenarioError("perception.side_camera = true needs perception.localizer "
                                    f"colour, not {localizer!r} (the CNN localiser knows only "
                                    "the main camera's view)")
            sensors.side_camera = add_camera(
                builder, world, scenario.side_camera, "side_",
                render_every_frame=scenario.side_camera.render_every_frame)
    if localizer != "none" and scenario.perception.radar:
        X_PR = radar_pose_in_paper(scenario.radar.position_m, scenario.radar.pitch_deg)
        sensors.radar = builder.AddNamedSystem("radar", RadarModel(
            scenario.radar, X_WP @ X_PR, world.thrown.index(),
            OBJECTS[scenario.throw.object].radar_snr_offset_db))
        world.connect_kinematics(builder, sensors.radar)
        builder.Connect(world.figure.GetOutputPort("reflectors"),
                        sensors.radar.GetInputPort("reflectors"))
    return sensors


def add_camera(builder: DiagramBuilder, world: CellWorld, config: DepthCameraConfig,
               prefix: str, render_every_frame: bool) -> CameraModel:
    """An RgbdSensor on the render scene and its CameraModel, at the configured mount."""
    rgbd = add_rgbd_sensor(builder, world.render.scene_graph, config,
                           name=f"{prefix}rgbd_sensor")
    thrown = world.thrown
    camera_model = builder.AddNamedSystem(f"{prefix}camera_model", CameraModel(
        # MultibodyPlant labels each body's geometry with the body's index.
        config, X_WP @ camera_mount(config), thrown.index(), int(thrown.index()),
        render_every_frame=render_every_frame, salt=f"{prefix}camera"))
    builder.Connect(rgbd.color_image_output_port(), camera_model.GetInputPort("color_image"))
    builder.Connect(rgbd.depth_image_32F_output_port(),
                    camera_model.GetInputPort("depth_image_32f"))
    builder.Connect(rgbd.label_image_output_port(), camera_model.GetInputPort("label_image"))
    world.connect_kinematics(builder, camera_model)
    return camera_model
