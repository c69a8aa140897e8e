"""The D435 as Drake's RgbdSensor rendered by RenderEngineVtk (the ideal images)."""

from __future__ import annotations

from pydrake.geometry import (
    ClippingRange,
    ColorRenderCamera,
    DepthRange,
    DepthRenderCamera,
    MakeRenderEngineVtk,
    RenderCameraCore,
    RenderEngineVtkParams,
    SceneGraph,
)
from pydrake.math import RigidTransform
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.sensors import CameraInfo, RgbdSensor

from drake_catch.frames import X_WP
from drake_catch.scenario import DepthCameraConfig
from drake_catch.world.mounting import camera_mount

RENDERER = "vtk"


def camera_info(config: DepthCameraConfig) -> CameraInfo:
    """Pinhole intrinsics of the colour stream (depth is aligned to it)."""
    return CameraInfo(config.width, config.height, config.focal_px, config.focal_px,
                      config.cx_px, config.cy_px)


def add_rgbd_sensor(builder: DiagramBuilder, scene_graph: SceneGraph,
                    config: DepthCameraConfig, name: str = "rgbd_sensor") -> RgbdSensor:
    """Adds the renderer (once) and an RgbdSensor at the camera's true mounting."""
    if not scene_graph.HasRenderer(RENDERER):
        scene_graph.AddRenderer(RENDERER, MakeRenderEngineVtk(RenderEngineVtkParams()))
    core = RenderCameraCore(RENDERER, camera_info(config), ClippingRange(0.05, 30.0),
                            RigidTransform())
    # Render the full range; the camera model applies the D435's limits.
    sensor = RgbdSensor(scene_graph.world_frame_id(),
                        X_WP @ camera_mount(config),
                        ColorRenderCamera(core, False),
                        DepthRenderCamera(core, DepthRange(0.06, 29.0)))
    builder.AddNamedSystem(name, sensor)
    builder.Connect(scene_graph.get_query_output_port(), sensor.query_object_input_port())
    return sensor
