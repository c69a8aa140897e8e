"""The cell's first step: the physical world, as the other steps find it.

The MultibodyPlant and its SceneGraph (Panda and basket, the thrown object, floor,
walls), the arm held at its home posture, air drag on the thrown object, the sprung
mount's rebound damper and the torque the arm feels through it, whether the thrown
object touches anything, the thrower's figure, and (for a camera) the render scene the
cameras see. `CellWorld` holds what later steps connect to.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.geometry import CollisionFilterDeclaration, SceneGraph
from pydrake.math import RigidTransform
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlant, MultibodyPlantConfig
from pydrake.multibody.tree import RigidBody
from pydrake.systems.framework import DiagramBuilder, OutputPort

from drake_catch.scenario import Scenario
from drake_catch.scenario.objects import OBJECTS
from drake_catch.world.aerodynamics import nominal_drag_per_m
from drake_catch.world.air_drag import AirDrag
from drake_catch.world.basket_mount import MountReactionTorque, RailReboundDamper
from drake_catch.world.contact import ContactSensor
from drake_catch.world.models import (
    BASKET_CENTER_FRAME,
    CellInstances,
    add_catching_cell_models,
)
from drake_catch.world.render_scene import RenderScene, add_render_scene
from drake_catch.world.strip_drag import StripDrag
from drake_catch.world.thrower_figure import ThrowerFigure


@dataclass
class CellWorld:
    """The world's systems and the ports and bodies the later steps connect to."""

    plant: MultibodyPlant
    scene_graph: SceneGraph
    instances: CellInstances
    thrown: RigidBody  # the thrown object's body ("piglet", whichever the scenario throws)
    basket: RigidBody
    X_BC: RigidTransform  # the basket centre in the basket's body frame
    nominal_drag_per_m: float
    thrown_contact: OutputPort  # 1 while the thrown object touches anything
    # The external joint torques the arm feels: the contact's, or with the sprung mount
    # the rail's spring and damper.
    panda_external_torque: OutputPort
    figure: ThrowerFigure
    render: RenderScene | None

    def connect_kinematics(self, builder: DiagramBuilder, system) -> None:
        """Connects the plant's body poses and velocities to the same-named inputs."""
        builder.Connect(self.plant.get_body_poses_output_port(),
                        system.GetInputPort("body_poses"))
        builder.Connect(self.plant.get_body_spatial_velocities_output_port(),
                        system.GetInputPort("body_spatial_velocities"))


def add_world(builder: DiagramBuilder, scenario: Scenario, q_home: np.ndarray,
              with_render_scene: bool) -> CellWorld:
    """Adds the plant with the arm at `q_home`, and everything that acts on the toy."""
    plant, scene_graph = _add_plant(builder, scenario)
    instances = add_catching_cell_models(plant, scenario.throw.object,
                                         scenario.robot.basket_mount)
    plant.Finalize()
    _exclude_robot_collisions(plant, scene_graph, instances)
    plant.SetDefaultPositions(instances.robot.panda, q_home)
    thrown = plant.GetBodyByName(scenario.throw.object, instances.thrown_object)
    k_drag = nominal_drag_per_m(scenario)
    _add_air_drag(builder, plant, thrown, scenario)
    contact = builder.AddNamedSystem("piglet_contact", ContactSensor(thrown.index()))
    builder.Connect(plant.get_contact_results_output_port(), contact.get_input_port())
    render = (add_render_scene(builder, plant, scenario.throw.object,
                               scenario.robot.basket_mount) if with_render_scene else None)
    figure = _add_thrower_figure(builder, scene_graph, render)
    return CellWorld(
        plant=plant, scene_graph=scene_graph, instances=instances, thrown=thrown,
        basket=plant.GetBodyByName("basket", instances.robot.basket),
        X_BC=plant.GetFrameByName(BASKET_CENTER_FRAME).GetFixedPoseInBodyFrame(),
        nominal_drag_per_m=k_drag, thrown_contact=contact.get_output_port(),
        panda_external_torque=_add_mount_physics(builder, plant, instances, scenario),
        figure=figure, render=render)


def _add_plant(builder: DiagramBuilder, scenario: Scenario):
    plant, scene_graph = AddMultibodyPlant(
        MultibodyPlantConfig(
            time_step=scenario.simulation.time_step_s,
            discrete_contact_approximation=scenario.simulation.contact_approximation,
            # Outputs computed from the current state, not sampled at the last step:
            # a throw set into the context must not see the previous throw's contacts.
            use_sampled_output_ports=False),
        builder)
    plant.set_name("plant")
    return plant, scene_graph


def _exclude_robot_collisions(plant: MultibodyPlant, scene_graph: SceneGraph,
                              instances: CellInstances) -> None:
    """The arm's self-contact and its contact with the pedestal are not modelled."""
    robot_bodies = []
    for instance in (instances.robot.panda, instances.robot.basket):
        robot_bodies += [plant.get_body(i) for i in plant.GetBodyIndices(instance)]
    cell_bodies = [plant.get_body(i) for i in plant.GetBodyIndices(instances.cell)]
    robot = plant.CollectRegisteredGeometries(robot_bodies)
    cell = plant.CollectRegisteredGeometries(cell_bodies)
    scene_graph.collision_filter_manager().Apply(
        CollisionFilterDeclaration().ExcludeWithin(robot).ExcludeBetween(robot, cell))


def _add_air_drag(builder: DiagramBuilder, plant: MultibodyPlant, thrown: RigidBody,
                  scenario: Scenario) -> None:
    """Quadratic drag at the centre (a round body) or by strips along its axis."""
    spec = OBJECTS[scenario.throw.object]
    if spec.strips:  # an elongated body: drag by attitude, with its moment
        drag = builder.AddNamedSystem("air_drag", StripDrag(
            thrown, spec.strips, spec.cross_drag_coefficient, spec.axial_drag_coefficient,
            scenario.aerodynamics.air_density_kg_m3))
        builder.Connect(plant.get_body_poses_output_port(), drag.GetInputPort("body_poses"))
        builder.Connect(plant.get_body_spatial_velocities_output_port(),
                        drag.GetInputPort("body_spatial_velocities"))
    else:
        drag = builder.AddNamedSystem("air_drag", AirDrag(thrown, scenario.aerodynamics))
        builder.Connect(plant.get_body_spatial_velocities_output_port(), drag.get_input_port())
    builder.Connect(drag.GetOutputPort("spatial_forces"),
                    plant.get_applied_spatial_force_input_port())


def _add_thrower_figure(builder: DiagramBuilder, scene_graph: SceneGraph,
                        render: RenderScene | None) -> ThrowerFigure:
    """The thrower, seen by the sensors (geometry only), in both scene graphs."""
    figure = builder.AddNamedSystem("thrower_figure", ThrowerFigure(
        scene_graph, render.scene_graph if render else None))
    builder.Connect(figure.GetOutputPort("geometry_pose"),
                    scene_graph.get_source_pose_port(figure.source_id))
    if render is not None:
        builder.Connect(figure.GetOutputPort("render_geometry_pose"),
                        render.scene_graph.get_source_pose_port(figure.render_source_id))
    return figure


def _add_mount_physics(builder: DiagramBuilder, plant: MultibodyPlant,
                       instances: CellInstances, scenario: Scenario) -> OutputPort:
    """The sprung mount's rebound damper; the external torque port the arm feels."""
    robot = instances.robot
    contact_torque = plant.get_generalized_contact_forces_output_port(robot.panda)
    if scenario.robot.basket_mount.kind != "sprung":
        return contact_torque
    # The arm feels the rail's spring and damper, not the contact itself.
    reaction = builder.AddNamedSystem("mount_reaction_torque", MountReactionTorque(
        plant, robot.panda, robot.basket))
    builder.Connect(contact_torque, reaction.GetInputPort("contact_torque"))
    builder.Connect(plant.get_state_output_port(), reaction.GetInputPort("plant_state"))
    builder.Connect(plant.get_generalized_acceleration_output_port(robot.basket),
                    reaction.GetInputPort("mount_acceleration"))
    rebound = builder.AddNamedSystem("rail_rebound_damper", RailReboundDamper(
        plant, robot.basket, scenario.robot.basket_mount))
    builder.Connect(plant.get_state_output_port(), rebound.GetInputPort("plant_state"))
    builder.Connect(rebound.GetOutputPort("generalized_force"),
                    plant.get_applied_generalized_force_input_port())
    return reaction.GetOutputPort("external_torque")
