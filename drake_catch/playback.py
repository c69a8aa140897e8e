"""Meshcat playback: Piglet's trace, the predicted intercept, the plane; HTML export.

PlaybackMarkers publishes into the same Meshcat recording as the MeshcatVisualizer,
keyed on simulation time, so the saved page replays them with the robot.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.geometry import (
    Box,
    Cylinder,
    Meshcat,
    MeshcatVisualizer,
    MeshcatVisualizerParams,
    Rgba,
    Role,
    Sphere,
)
from pydrake.math import RigidTransform
from pydrake.systems.framework import DiagramBuilder, LeafSystem, OutputPort

from drake_catch.contracts import CAMERA_SENSORS, InterceptEstimate, Track, intercept_model_value
from drake_catch.files import write_text_atomically
from drake_catch.frames import X_WP, plane_point_to_world
from drake_catch.scenario import PlaybackConfig
from drake_catch.world.cell_world import CellWorld

ROOT = "/drake_catch"
TRACE_PATH = f"{ROOT}/piglet_trace"
INTERCEPT_PATH = f"{ROOT}/predicted_intercept"
PLANE_PATH = f"{ROOT}/interception_plane"
DETECTIONS_PATH = f"{ROOT}/detections"

TRACE_COLOUR = Rgba(0.75, 0.2, 0.5, 0.9)
INTERCEPT_COLOUR = Rgba(0.1, 0.75, 0.3, 0.8)
PLANE_COLOUR = Rgba(0.3, 0.55, 0.9, 0.12)
CAMERA_COLOUR = Rgba(1.0, 0.6, 0.0, 0.9)
RADAR_COLOUR = Rgba(0.0, 0.8, 0.9, 0.9)

# Shapes whose local z is paper Z (world x): a box or disc lying in the plane.
_R_W_PLANE = X_WP.rotation()


# The opening view: from high in the corner behind the robot, down the cell, so that the
# thrower, the whole flight and the arm are all in it (tests/test_playback.py projects
# them through Meshcat's default 75 deg camera).
CAMERA_IN_WORLD_M = np.array([-0.7, -1.85, 3.8])
CAMERA_TARGET_IN_WORLD_M = np.array([2.5, 0.3, 1.5])
CAMERA_FIELD_OF_VIEW_DEG = 75.0  # Meshcat's default perspective camera, vertical


def set_up_scene(meshcat: Meshcat, home_xy_m: np.ndarray) -> None:
    """The camera view, and a faint 1.2 m x 1.0 m panel on the plane Z = -0.4 m."""
    meshcat.SetCameraPose(CAMERA_IN_WORLD_M, CAMERA_TARGET_IN_WORLD_M)
    meshcat.SetProperty("/Grid", "visible", False)
    meshcat.SetObject(PLANE_PATH, Box(1.2, 1.0, 0.002), PLANE_COLOUR)
    meshcat.SetTransform(PLANE_PATH, RigidTransform(_R_W_PLANE, plane_point_to_world(home_xy_m)))


class PlaybackMarkers(LeafSystem):
    """Draws breadcrumbs of Piglet's path and the current predicted interception point."""

    def __init__(self, meshcat: Meshcat, piglet_body_index, trace_hz: float):
        super().__init__()
        self._meshcat = meshcat
        self._body = int(piglet_body_index)
        self._trace_hz = trace_hz
        self._poses = self.DeclareAbstractInputPort(
            "body_poses", AbstractValue.Make([RigidTransform()]))
        self._intercept = self.DeclareAbstractInputPort("intercept", intercept_model_value())
        self.DeclarePeriodicPublishEvent(1.0 / trace_hz, 0.0, self._publish)
        meshcat.SetObject(INTERCEPT_PATH, Cylinder(0.075, 0.004), INTERCEPT_COLOUR)

    def _publish(self, context) -> None:
        t = context.get_time()
        index = int(round(t * self._trace_hz))
        path = f"{TRACE_PATH}/{index:05d}"
        p_W = self._poses.Eval(context)[self._body].translation()
        self._meshcat.SetObject(path, Sphere(0.01), TRACE_COLOUR)
        self._meshcat.SetTransform(path, RigidTransform(p_W))
        self._meshcat.SetProperty(path, "visible", False, 0.0)
        self._meshcat.SetProperty(path, "visible", True, t)
        estimate = self._intercept.Eval(context)
        valid = isinstance(estimate, InterceptEstimate)
        if valid:
            X = RigidTransform(_R_W_PLANE, plane_point_to_world(estimate.point_m))
            self._meshcat.SetTransform(INTERCEPT_PATH, X, t)
        self._meshcat.SetProperty(INTERCEPT_PATH, "visible", valid, t)


def clear_markers(meshcat: Meshcat) -> None:
    """Removes the previous throw's trace and detections before the next recording."""
    meshcat.Delete(TRACE_PATH)
    meshcat.Delete(DETECTIONS_PATH)


def add_detections(meshcat: Meshcat, track: Track) -> None:
    """Each detection of the track as a small marker, shown from its capture time."""
    for i, detection in enumerate(track.detections):
        path = f"{DETECTIONS_PATH}/{detection.sensor.value}/{i:04d}"
        colour = CAMERA_COLOUR if detection.sensor in CAMERA_SENSORS else RADAR_COLOUR
        meshcat.SetObject(path, Sphere(0.015), colour)
        meshcat.SetTransform(path, RigidTransform(X_WP @ np.asarray(detection.position_m)))
        meshcat.SetProperty(path, "visible", False, 0.0)
        meshcat.SetProperty(path, "visible", True, detection.capture_time_s)


def _css(colour: Rgba) -> str:
    """The colour for a legend swatch: as drawn, but at least half opaque to be seen."""
    return (f"rgba({round(255 * colour.r())}, {round(255 * colour.g())}, "
            f"{round(255 * colour.b())}, {max(colour.a(), 0.5):.2f})")


LEGEND = ((TRACE_COLOUR, "the toy's path (breadcrumbs as it flies)"),
          (INTERCEPT_COLOUR, "the predicted interception point, as the arm was told it"),
          (PLANE_COLOUR, "the interception plane, Z = -0.4 m"),
          (CAMERA_COLOUR, "the camera's detections"),
          (RADAR_COLOUR, "the radar's detections"))


def playback_page(html: str, record: dict) -> str:
    """Meshcat's static page titled with the throw (seed, pipeline, outcome), with a legend.

    `record` is the throw's record (drake_catch.experiments.records.throw_record).
    """
    pipeline = (record["predictor"] if record["localizer"] == "none"
                else f"{record['localizer']}+{record['predictor']}")
    miss = record.get("miss_distance_m")
    title = (f"drake-catch: seed {record['seed']}, {record['distance_m']:.2f} m, {pipeline}: "
             f"{record['outcome']}" + ("" if miss is None else f", miss {100 * miss:.1f} cm"))
    rows = "".join(f'<div><span style="display:inline-block;width:12px;height:12px;'
                   f'margin-right:6px;background:{_css(colour)}"></span>{text}</div>'
                   for colour, text in LEGEND)
    legend = ('<div id="drake-catch-legend" style="position:fixed;left:8px;top:8px;'
              'z-index:10;padding:6px 8px;background:rgba(255,255,255,0.85);'
              'font:12px sans-serif;border-radius:4px">'
              f'<div style="font-weight:bold;margin-bottom:4px">{title}</div>{rows}</div>')
    html = re.sub(r"<title>.*?</title>", f"<title>{title}</title>", html, count=1)
    return re.sub(r"(<body[^>]*>)", lambda m: m.group(1) + legend, html, count=1)


def write_html_atomically(html: str, path: Path) -> None:
    """Writes `html` to `path` through a temporary file, so no half-written page remains."""
    write_text_atomically(path, html)


def add_playback(builder: DiagramBuilder, world: CellWorld, intercept_port: OutputPort,
                 meshcat: Meshcat, home_xy_m: np.ndarray,
                 config: PlaybackConfig) -> MeshcatVisualizer:
    """The cell's playback step: Drake's MeshcatVisualizer and the toy's markers."""
    meshcat.Delete()
    visualizer = MeshcatVisualizer.AddToBuilder(
        builder, world.scene_graph, meshcat,
        MeshcatVisualizerParams(publish_period=1.0 / config.frames_per_second,
                                role=Role.kIllustration))
    markers = builder.AddNamedSystem("playback_markers", PlaybackMarkers(
        meshcat, world.thrown.index(), config.trace_hz))
    builder.Connect(world.plant.get_body_poses_output_port(), markers.GetInputPort("body_poses"))
    builder.Connect(intercept_port, markers.GetInputPort("intercept"))
    set_up_scene(meshcat, home_xy_m)
    return visualizer
