"""FrameRig: renders single camera frames of a thrown object in flight, for the localiser.

The object is Piglet unless the scenario's `throw.object` names another. The same cell,
camera mounting, RgbdSensor and CameraModel as the closed loop, but without dynamics:
the object's pose and velocity at a chosen time of a drag flight are put into the
plant's context and one frame is rendered (a rendering, not a simulation, so setting
the pose steers nothing). To vary "environmental and lighting conditions" as the paper
did, each rig renders one environment: its own lights (ceiling lamps of random colour
temperature and strength plus a dimmer camera-side fill, set in its VTK renderer) and
its own backdrop panels (posters, cabinets, boards) on the walls and ceiling in the
camera's view. Panel colours keep out of the scenario's colour-filter range (the thrown
object's) under every lamp, so that the colour-filter labels stay meaningful.
"""

from __future__ import annotations

import colorsys
import functools
from dataclasses import dataclass

import numpy as np
from pydrake.geometry import (
    Box,
    ClippingRange,
    ColorRenderCamera,
    DepthRange,
    DepthRenderCamera,
    GeometryInstance,
    LightParameter,
    MakeRenderEngineVtk,
    PerceptionProperties,
    RenderCameraCore,
    RenderEngineVtkParams,
    RenderLabel,
    Rgba,
)
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.sensors import RgbdSensor

from drake_catch.control.home_pose import solve_home_posture
from drake_catch.frames import X_WP, paper_to_world_vector
from drake_catch.scenario import Scenario
from drake_catch.scenario.objects import OBJECTS
from drake_catch.sensors.camera import camera_info
from drake_catch.sensors.camera_model import CameraModel
from drake_catch.world.models import add_cell, add_robot, add_thrown_object
from drake_catch.world.mounting import camera_mount
from drake_catch.world.thrower_figure import ReleaseState, ThrowerFigure

BACKDROP_LABEL = RenderLabel(900)
# Panels keep their apparent colour, under any lamp of 2700-6500 K, out of the colour
# filter's HSV box grown by these clearances [OpenCV units], so that no poster becomes
# the object: its hue this far from the filter's hue range, or its saturation this far
# below the filter's lowest.
HUE_CLEARANCE_CV = 8
SATURATION_CLEARANCE_CV = 30
# Piglet's datasets were made, before other objects, with panel hues of 12-250 degrees;
# that arc is kept for Piglet's pink so that their seeds draw the same panels.
PIGLET = OBJECTS["piglet"]
PIGLET_HUE_RANGE_CV = (PIGLET.hsv_lower[0], PIGLET.hsv_upper[0])
PIGLET_PANEL_HUES_DEG = (12.0, 250.0)
PANEL_SATURATIONS = (0.2, 0.9)


@dataclass(frozen=True)
class Panel:
    """A flat box of one colour, anchored in the world."""

    size_m: tuple[float, float, float]
    X_W: RigidTransform
    rgba: tuple[float, float, float, float]


@dataclass(frozen=True)
class Environment:
    """One lab condition: its lights and its backdrop panels."""

    lights: tuple[LightParameter, ...]
    panels: tuple[Panel, ...]


def _lamp_rgb(kelvin: float) -> tuple[float, float, float]:
    """Approximate RGB of a lamp of colour temperature `kelvin` (2700-6500 K)."""
    warm, cool = np.array([1.0, 0.80, 0.58]), np.array([0.92, 0.96, 1.0])
    w = (kelvin - 2700.0) / (6500.0 - 2700.0)
    return tuple(float(v) for v in (1 - w) * warm + w * cool)


def _hue_distance_cv(hue_cv: float, low_cv: float, high_cv: float) -> float:
    """How far an OpenCV hue lies outside [low, high] on the 180-unit hue circle."""
    if (hue_cv - low_cv) % 180.0 <= (high_cv - low_cv) % 180.0:
        return 0.0
    return min((low_cv - hue_cv) % 180.0, (hue_cv - high_cv) % 180.0)


def panel_colour_is_clear(rgb: np.ndarray, hsv_lower: tuple[int, int, int],
                          hsv_upper: tuple[int, int, int]) -> bool:
    """Whether a panel of this colour stays out of the filter's grown HSV box.

    Checked under a 2700 K, a 4600 K, a 6500 K and a white lamp.
    """
    tints = [np.array(_lamp_rgb(k)) for k in (2700.0, 4600.0, 6500.0)] + [np.ones(3)]
    for tint in tints:
        hue, saturation, _ = colorsys.rgb_to_hsv(*(np.asarray(rgb) * tint))
        if (_hue_distance_cv(180.0 * hue, hsv_lower[0], hsv_upper[0]) < HUE_CLEARANCE_CV
                and 255.0 * saturation >= hsv_lower[1] - SATURATION_CLEARANCE_CV):
            return False
    return True


@functools.cache
def panel_hue_bins_deg(hsv_lower: tuple[int, int, int], hsv_upper: tuple[int, int, int]
                       ) -> tuple[int, ...]:
    """The whole-degree hue bins a panel may take for the filter's HSV range.

    Those clear (`panel_colour_is_clear`) at every saturation a panel is drawn with,
    across the bin.
    """
    return tuple(hue_deg for hue_deg in range(360) if all(
        panel_colour_is_clear(np.array(colorsys.hsv_to_rgb(h / 360.0, saturation, 0.8)),
                              hsv_lower, hsv_upper)
        for h in np.linspace(hue_deg, hue_deg + 1.0, 3)
        for saturation in np.linspace(*PANEL_SATURATIONS, 15)))


def _panel_colour(rng: np.random.Generator, hsv_lower: tuple[int, int, int],
                  hsv_upper: tuple[int, int, int]) -> tuple[float, float, float, float]:
    """A colour well outside the object's HSV range, even under tinted light."""
    if rng.uniform() < 0.35:  # greys, whites, blacks
        v = rng.uniform(0.1, 0.95)
        return (v, v, v, 1.0)
    if (hsv_lower[0], hsv_upper[0]) == PIGLET_HUE_RANGE_CV:
        hue_deg = rng.uniform(*PIGLET_PANEL_HUES_DEG)
    else:
        bins = panel_hue_bins_deg(tuple(hsv_lower), tuple(hsv_upper))
        hue_deg = bins[int(rng.integers(len(bins)))] + rng.uniform()
    r, g, b = colorsys.hsv_to_rgb(hue_deg / 360.0, rng.uniform(*PANEL_SATURATIONS),
                                  rng.uniform(0.25, 0.95))
    return (r, g, b, 1.0)


def sample_environment(rng: np.random.Generator,
                       hsv_lower: tuple[int, int, int] = PIGLET.hsv_lower,
                       hsv_upper: tuple[int, int, int] = PIGLET.hsv_upper) -> Environment:
    """Random lights and panels on the far wall, the side walls and the ceiling.

    No panel takes the colour filter's HSV range (OpenCV; Piglet's pink unless given).
    """
    def colour() -> tuple[float, float, float, float]:
        return _panel_colour(rng, hsv_lower, hsv_upper)

    lights = [LightParameter(type="directional", frame="camera",
                             color=Rgba(*_lamp_rgb(rng.uniform(2700, 6500)), 1.0),
                             intensity=float(rng.uniform(0.15, 0.6)),
                             direction=np.array([0.0, 0.0, 1.0]))]
    for _ in range(int(rng.integers(1, 4))):
        lights.append(LightParameter(
            type="point", frame="world",
            color=Rgba(*_lamp_rgb(rng.uniform(2700, 6500)), 1.0),
            intensity=float(rng.uniform(0.3, 1.0)),
            position=np.array([rng.uniform(1.0, 7.5), rng.uniform(-1.8, 1.8), 3.9]),
            attenuation_values=np.array([1.0, 0.0, 0.0])))
    panels = []
    for _ in range(int(rng.integers(3, 9))):  # far wall (world x = 8.2 m)
        w, h = rng.uniform(0.3, 2.0), rng.uniform(0.3, 2.0)
        panels.append(Panel((0.02, w, h), RigidTransform(
            [8.19, rng.uniform(-1.9, 1.9), rng.uniform(1.0, 3.9)]), colour()))
    for _ in range(int(rng.integers(2, 7))):  # side walls (world y = +-2.0 m)
        side = rng.choice([-1.0, 1.0])
        w, h = rng.uniform(0.3, 2.5), rng.uniform(0.3, 1.8)
        panels.append(Panel((w, 0.02, h), RigidTransform(
            [rng.uniform(2.0, 8.0), side * 1.99, rng.uniform(1.5, 3.8)]), colour()))
    for _ in range(int(rng.integers(1, 5))):  # ceiling (world z = 4.0 m): lamps, beams
        w, d = rng.uniform(0.2, 3.0), rng.uniform(0.1, 1.0)
        panels.append(Panel((d, w, 0.04), RigidTransform(
            RotationMatrix.MakeZRotation(rng.uniform(-0.3, 0.3)),
            [rng.uniform(2.0, 8.0), rng.uniform(-1.8, 1.8), 3.97]), colour()))
    return Environment(tuple(lights), tuple(panels))


@dataclass(frozen=True)
class RenderedFrame:
    """One processed frame and the truth about the thrown object in it."""

    colour: np.ndarray  # (H, W, 3) uint8
    depth_m: np.ndarray  # (H, W) float32, 0 = invalid
    visible_px: int  # the object's pixels in the (ideal) label image
    p_P: np.ndarray  # the object's body origin (its centre) in the paper frame [m]
    mask: np.ndarray  # (H, W) bool: the object's pixels in the label image, at capture time


class FrameRig:
    """The cell in one environment, its RgbdSensor and the scenario's camera model."""

    def __init__(self, scenario: Scenario, environment: Environment):
        self.scenario = scenario
        builder = DiagramBuilder()
        plant, scene_graph = AddMultibodyPlant(MultibodyPlantConfig(time_step=0.0), builder)
        robot = add_robot(plant)
        add_thrown_object(plant, scenario.throw.object)
        add_cell(plant)
        plant.Finalize()
        home_xy = scenario.robot.home_xy_m
        plant.SetDefaultPositions(robot.panda, np.array(solve_home_posture(
            float(home_xy[0]), float(home_xy[1]), scenario.robot.basket_tilt_deg)))
        self._plant = plant
        self._body = plant.GetBodyByName(scenario.throw.object)
        self._figure = builder.AddNamedSystem("thrower_figure", ThrowerFigure(scene_graph))
        builder.Connect(self._figure.GetOutputPort("geometry_pose"),
                        scene_graph.get_source_pose_port(self._figure.source_id))
        camera = scenario.camera
        self.X_PC = camera_mount(camera)
        scene_graph.AddRenderer("environment", MakeRenderEngineVtk(
            RenderEngineVtkParams(lights=list(environment.lights))))
        source = scene_graph.RegisterSource("backdrop")
        for j, panel in enumerate(environment.panels):
            instance = GeometryInstance(panel.X_W, Box(*panel.size_m), f"panel_{j}")
            properties = PerceptionProperties()
            properties.AddProperty("phong", "diffuse", Rgba(*panel.rgba))
            properties.AddProperty("label", "id", BACKDROP_LABEL)
            instance.set_perception_properties(properties)
            scene_graph.RegisterAnchoredGeometry(source, instance)
        core = RenderCameraCore("environment", camera_info(camera), ClippingRange(0.05, 30.0),
                                RigidTransform())
        self._sensor = builder.AddNamedSystem("rgbd_sensor", RgbdSensor(
            scene_graph.world_frame_id(), X_WP @ self.X_PC,
            ColorRenderCamera(core, False), DepthRenderCamera(core, DepthRange(0.06, 29.0))))
        builder.Connect(scene_graph.get_query_output_port(),
                        self._sensor.query_object_input_port())
        self._model = builder.AddNamedSystem("camera_model", CameraModel(
            camera, X_WP @ self.X_PC, self._body.index(), int(self._body.index())))
        first = self._sensor
        builder.Connect(first.color_image_output_port(), self._model.GetInputPort("color_image"))
        builder.Connect(first.depth_image_32F_output_port(),
                        self._model.GetInputPort("depth_image_32f"))
        builder.Connect(first.label_image_output_port(), self._model.GetInputPort("label_image"))
        builder.Connect(plant.get_body_poses_output_port(), self._model.GetInputPort("body_poses"))
        builder.Connect(plant.get_body_spatial_velocities_output_port(),
                        self._model.GetInputPort("body_spatial_velocities"))
        self._diagram = builder.Build()
        self._context = self._diagram.CreateDefaultContext()

    def render(self, time_s: float, release: ReleaseState,
               p_P: np.ndarray, v_P: np.ndarray, R_P: RotationMatrix, w_P: np.ndarray,
               seed: int) -> RenderedFrame:
        """The object at (p, R) moving at (v, w), the thrower `time_s` after `release`."""
        context = self._context
        context.SetTime(time_s)
        self._figure.set_release(self._figure.GetMyMutableContextFromRoot(context), release)
        plant_context = self._plant.GetMyMutableContextFromRoot(context)
        X_WB = X_WP @ RigidTransform(R_P, np.asarray(p_P, dtype=float))
        self._plant.SetFreeBodyPose(plant_context, self._body, X_WB)
        self._plant.SetFreeBodySpatialVelocity(plant_context, self._body, SpatialVelocity(
            w=paper_to_world_vector(w_P), v=paper_to_world_vector(v_P)))
        sensor = self._sensor
        sensor_context = sensor.GetMyContextFromRoot(context)
        colour = np.array(sensor.color_image_output_port().Eval(sensor_context).data[:, :, :3])
        depth = np.array(sensor.depth_image_32F_output_port().Eval(sensor_context).data[:, :, 0],
                         dtype=np.float32)
        labels = np.array(sensor.label_image_output_port().Eval(sensor_context).data[:, :, 0])
        model_context = self._model.GetMyMutableContextFromRoot(context)
        self._model.set_seed(model_context, seed)
        mask = labels == int(self._body.index())
        colour, depth = self._model.process(model_context, colour, depth, labels, 0)
        return RenderedFrame(colour=colour, depth_m=depth, visible_px=int(mask.sum()),
                             p_P=np.asarray(p_P, dtype=float), mask=mask)
