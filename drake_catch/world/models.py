"""Loads the project's own model files (models/) into a MultibodyPlant."""

from __future__ import annotations

import functools
from dataclasses import dataclass

from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import ModelInstanceIndex

from drake_catch.assets import make_parser, package_url, shipped_file
from drake_catch.frames import ROBOT_BASE_IN_WORLD_M
from drake_catch.scenario import BasketMountConfig
from drake_catch.world.basket_mount import add_sprung_mount

# The shipped files (drake_catch.assets), loaded by their package:// URLs.
PANDA_URDF = shipped_file("panda_arm.urdf")
BASKET_SDF = shipped_file("basket.sdf")
SPRUNG_BASKET_SDF = shipped_file("basket_sprung.sdf")
# The same cups with a memory-foam pad (world/foam_pad.py), by (mount kind, padded).
BASKET_SDFS = {("rigid", False): BASKET_SDF, ("sprung", False): SPRUNG_BASKET_SDF,
               ("rigid", True): shipped_file("basket_padded.sdf"),
               ("sprung", True): shipped_file("basket_sprung_padded.sdf")}
PIGLET_SDF = shipped_file("piglet.sdf")
CELL_SDF = shipped_file("cell.sdf")

PANDA_JOINTS = tuple(f"panda_joint{i}" for i in range(1, 8))
BASKET_CENTER_FRAME = "basket_center"


@dataclass(frozen=True)
class RobotInstances:
    panda: ModelInstanceIndex
    basket: ModelInstanceIndex


def add_robot(plant: MultibodyPlant, mount: BasketMountConfig | None = None) -> RobotInstances:
    """The Panda on its pedestal with the basket on the flange (panda_link8).

    The basket is rigid unless `mount.kind` is sprung (world/basket_mount.py), bare
    unless `mount.pad` names a pad (world/foam_pad.py); the controller's own model of
    the arm is always the rigid cup, padded like the real one.
    """
    parser = make_parser(plant)
    panda = parser.AddModels(url=package_url(PANDA_URDF.name))[0]
    sprung = mount is not None and mount.kind == "sprung"
    padded = mount is not None and mount.pad != "none"
    basket = parser.AddModels(
        url=package_url(BASKET_SDFS["sprung" if sprung else "rigid", padded].name))[0]
    if sprung:
        add_sprung_mount(plant, basket, mount)
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("panda_link0", panda),
                     RigidTransform(ROBOT_BASE_IN_WORLD_M))
    plant.WeldFrames(plant.GetFrameByName("panda_link8", panda),
                     plant.GetFrameByName("basket", basket))
    return RobotInstances(panda=panda, basket=basket)


def add_piglet(plant: MultibodyPlant) -> ModelInstanceIndex:
    """Piglet as a free body."""
    return add_thrown_object(plant, "piglet")


def add_thrown_object(plant: MultibodyPlant, name: str) -> ModelInstanceIndex:
    """The thrown object models/<name>.sdf (one free body, also named `name`)."""
    return make_parser(plant).AddModels(url=package_url(f"{name}.sdf"))[0]


@functools.cache
def thrown_object_mass_kg(name: str) -> float:
    """The mass of models/<name>.sdf [kg], read from the model file itself."""
    plant = MultibodyPlant(0.0)
    instance = add_thrown_object(plant, name)
    return sum(plant.get_body(i).default_mass() for i in plant.GetBodyIndices(instance))


def add_cell(plant: MultibodyPlant) -> ModelInstanceIndex:
    """Floor, walls and pedestal (a static model)."""
    return make_parser(plant).AddModels(url=package_url(CELL_SDF.name))[0]


@dataclass(frozen=True)
class CellInstances:
    robot: RobotInstances
    thrown_object: ModelInstanceIndex
    cell: ModelInstanceIndex


def add_catching_cell_models(plant: MultibodyPlant, thrown_object: str = "piglet",
                             mount: BasketMountConfig | None = None) -> CellInstances:
    """Robot, the thrown object (Piglet unless named) and the static cell, in this order.

    Two plants loaded with it, with the same object, have the same bodies, body indices
    (render labels) and state layout.
    """
    robot = add_robot(plant, mount)
    thrown = add_thrown_object(plant, thrown_object)
    return CellInstances(robot=robot, thrown_object=thrown, cell=add_cell(plant))
