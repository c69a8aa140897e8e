"""The camera's render twin (world.render_scene) renders what the plant's own SceneGraph
would: the same images pixel for pixel, with Piglet in flight and the thrower mid-swing
(a 1 cm shift of Piglet changes some 1700 colour pixels; the arm is behind the camera)."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlant, MultibodyPlantConfig
from pydrake.systems.framework import DiagramBuilder

from drake_catch.cell import build_cell
from drake_catch.frames import X_WP
from drake_catch.scenario import Scenario
from drake_catch.sensors.camera import add_rgbd_sensor
from drake_catch.world.models import add_catching_cell_models, add_piglet
from drake_catch.world.render_scene import add_render_scene
from drake_catch.world.thrower_figure import ReleaseState, ThrowerFigure

RELEASE = ReleaseState(position_m=(0.1, 1.2, 5.9), velocity_m_s=(0.2, 4.5, -6.0))
T_S = 0.08  # mid-swing: the figure's arm is in view and moving


def _state(plant: MultibodyPlant) -> np.ndarray:
    """A plant state away from every default: arm moved, Piglet in flight, tilted."""
    context = plant.CreateDefaultContext()
    q = plant.GetPositions(context)
    q[:7] = [0.3, -0.4, 0.2, -2.0, 0.1, 1.9, 0.5]
    plant.SetPositions(context, q)
    plant.SetFreeBodyPose(context, plant.GetBodyByName("piglet"), X_WP @ RigidTransform(
        [0.05, 1.1, 3.0]) @ RigidTransform(RollPitchYaw(0.4, -0.3, 1.2), [0, 0, 0]))
    return plant.GetPositionsAndVelocities(context)


def _images(diagram, plant, figure, rgbd, x: np.ndarray):
    context = diagram.CreateDefaultContext()
    context.SetTime(T_S)
    plant.SetPositionsAndVelocities(plant.GetMyMutableContextFromRoot(context), x)
    figure.set_release(figure.GetMyMutableContextFromRoot(context), RELEASE)
    sensor_context = rgbd.GetMyContextFromRoot(context)
    return (np.array(rgbd.color_image_output_port().Eval(sensor_context).data),
            np.array(rgbd.depth_image_32F_output_port().Eval(sensor_context).data),
            np.array(rgbd.label_image_output_port().Eval(sensor_context).data))


def _reference_images(x: np.ndarray):
    """The renderer on the plant's own SceneGraph, as before the twin existed."""
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(MultibodyPlantConfig(time_step=0.001), builder)
    add_catching_cell_models(plant, mount=Scenario().robot.basket_mount)
    plant.Finalize()
    figure = builder.AddSystem(ThrowerFigure(scene_graph))
    builder.Connect(figure.GetOutputPort("geometry_pose"),
                    scene_graph.get_source_pose_port(figure.source_id))
    rgbd = add_rgbd_sensor(builder, scene_graph, Scenario().camera)
    return _images(builder.Build(), plant, figure, rgbd, x)


def test_twin_renders_the_plants_own_scene_pixel_for_pixel():
    scenario = Scenario()
    scenario.perception.localizer, scenario.predictor.name = "colour", "ekf"
    cell = build_cell(scenario)
    x = _state(cell.plant)
    rgbd = cell.diagram.GetSubsystemByName("rgbd_sensor")
    colour, depth, label = _images(cell.diagram, cell.plant, cell.figure, rgbd, x)
    ref_colour, ref_depth, ref_label = _reference_images(x)
    # The scene is not empty: Piglet and the thrower are in view.
    piglet_label = int(cell.piglet.index())
    assert np.count_nonzero(label == piglet_label) > 50
    assert np.count_nonzero(label == 30000) > 50  # the thrower figure
    np.testing.assert_array_equal(label, ref_label)
    np.testing.assert_array_equal(colour, ref_colour)
    np.testing.assert_array_equal(depth, ref_depth)


def test_cells_without_a_camera_have_no_render_scene():
    cell = build_cell(Scenario())  # oracle, no localiser
    assert cell.render_scene is None
    assert not cell.diagram.HasSubsystemNamed("render_scene_graph")


def test_a_plant_with_other_models_is_refused():
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlant(MultibodyPlantConfig(time_step=0.001), builder)
    add_piglet(plant)
    plant.Finalize()
    with pytest.raises(ValueError, match="render twin does not match"):
        add_render_scene(builder, plant)
