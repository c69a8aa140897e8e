"""The basket, Piglet and cell model files."""

import colorsys
import re

import numpy as np
import pytest
from pydrake.geometry import Role
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.framework import DiagramBuilder

from drake_catch import judge
from drake_catch.frames import ROBOT_BASE_IN_WORLD_M
from drake_catch.world import model_files as make_models
from drake_catch.world import models


@pytest.fixture(scope="module")
def scene():
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.001)
    models.add_robot(plant)
    models.add_piglet(plant)
    models.add_cell(plant)
    plant.Finalize()
    return plant, scene_graph


def test_generated_model_files_are_current():
    assert models.PANDA_URDF.read_text() == make_models.make_urdf()
    assert models.BASKET_SDF.read_text() == make_models.make_basket_sdf()
    assert models.SPRUNG_BASKET_SDF.read_text() == make_models.make_sprung_basket_sdf()
    assert models.BASKET_SDFS["rigid", True].read_text() == make_models.make_basket_sdf(
        make_models.PAD)
    assert models.BASKET_SDFS["sprung", True].read_text() == (
        make_models.make_sprung_basket_sdf(make_models.PAD))


def test_judge_uses_the_basket_geometry():
    assert judge.BASKET_INNER_RADIUS_M == make_models.BASKET_INNER_RADIUS_M == 0.075
    assert judge.BASKET_DEPTH_M == make_models.BASKET_RIM_HEIGHT_M


def test_basket_walls_are_thicker_than_a_10_m_s_body_moves_in_one_step():
    travel_per_step_m = 10.0 * 0.001
    assert make_models.BASKET_WALL_M > travel_per_step_m
    assert make_models.BASKET_BOTTOM_M > travel_per_step_m


def _diffuse_colours(plant, scene_graph, instance_name):
    inspector = scene_graph.model_inspector()
    instance = plant.GetModelInstanceByName(instance_name)
    colours = []
    for body_index in plant.GetBodyIndices(instance):
        frame = plant.GetBodyFrameIdOrThrow(body_index)
        for gid in inspector.GetGeometries(frame, Role.kIllustration):
            props = inspector.GetIllustrationProperties(gid)
            colours.append(props.GetProperty("phong", "diffuse"))
    return colours


def _is_pink(rgba) -> bool:
    h, s, v = colorsys.rgb_to_hsv(rgba.r(), rgba.g(), rgba.b())
    return 0.85 <= h <= 0.97 and s >= 0.3 and v >= 0.5


def test_piglet_is_pink_and_nothing_else_is(scene):
    plant, scene_graph = scene
    assert all(_is_pink(c) for c in _diffuse_colours(plant, scene_graph, "piglet"))
    for name in ("panda", "basket", "cell"):
        assert not any(_is_pink(c) for c in _diffuse_colours(plant, scene_graph, name)), name


def test_piglet_size_and_mass(scene):
    plant, _ = scene
    piglet = plant.GetBodyByName("piglet")
    assert piglet.default_mass() == pytest.approx(0.15)
    # Extent from tail to snout, read from the model's visual poses and radii.
    text = models.PIGLET_SDF.read_text()
    body_x, body_rx = -0.015, 0.06
    snout = re.search(r'name="snout">\s*<pose>([\d.\-]+)', text)
    snout_tip = float(snout.group(1)) + 0.01
    length = snout_tip - (body_x - body_rx)
    assert 0.15 <= length <= 0.20


def test_cell_is_a_lab_8_to_9_m_long_and_holds_the_robot(scene):
    text = models.CELL_SDF.read_text()
    floor = re.search(r'name="floor"><pose>([\d.\-]+) .*?<size>([\d.]+)', text)
    length = float(floor.group(2))
    assert 8.0 <= length <= 9.0
    pedestal = re.search(r'name="pedestal"><pose>[\d.\-]+ [\d.\-]+ ([\d.]+).*?<size>'
                         r'[\d.]+ [\d.]+ ([\d.]+)', text)
    top = float(pedestal.group(1)) + float(pedestal.group(2)) / 2
    assert top == pytest.approx(ROBOT_BASE_IN_WORLD_M[2])
    assert np.isfinite(length)
