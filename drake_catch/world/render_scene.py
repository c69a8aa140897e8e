"""The scene the camera renders: a kinematic twin of the cell on a SceneGraph of its own.

SceneGraph moves every one of its renderer's objects whenever one of its geometry queries
is evaluated with new poses, and the plant asks for contacts at every 1 ms step: with
the camera's renderer on the plant's SceneGraph, about 0.15 ms of each step goes into
moving VTK actors for frames that are rendered 30 times a second. Here the renderer
sits on a second SceneGraph whose geometry comes from a copy of the plant that is never
simulated (the same model files, added in the same order: the same shapes, materials
and render labels), posed from the simulated plant's state by Drake's
MultibodyPositionToGeometryPose. Its poses are computed only when the camera renders,
and its images are those of the plant's own SceneGraph, pixel for pixel.
"""

from __future__ import annotations

from dataclasses import dataclass

from pydrake.geometry import SceneGraph
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.rendering import MultibodyPositionToGeometryPose

from drake_catch.scenario import BasketMountConfig
from drake_catch.world.models import add_catching_cell_models


@dataclass
class RenderScene:
    """The renderer's SceneGraph and the twin plant that gives it the cell's geometry."""

    scene_graph: SceneGraph
    # MultibodyPositionToGeometryPose only refers to the twin: this keeps it alive.
    twin_plant: MultibodyPlant


def add_render_scene(builder: DiagramBuilder, plant: MultibodyPlant,
                     thrown_object: str = "piglet",
                     mount: BasketMountConfig | None = None) -> RenderScene:
    """Adds the render SceneGraph, posed from `plant`'s state.

    `plant` must hold the models of `add_catching_cell_models` (with this thrown
    object and basket mount) and nothing else.
    """
    scene_graph = builder.AddNamedSystem("render_scene_graph", SceneGraph())
    twin = MultibodyPlant(time_step=0.0)  # geometry and kinematics only; never stepped
    twin.set_name("render_twin")
    twin.RegisterAsSourceForSceneGraph(scene_graph)
    add_catching_cell_models(twin, thrown_object, mount)
    twin.Finalize()
    if (twin.num_bodies() != plant.num_bodies()
            or twin.num_multibody_states() != plant.num_multibody_states()):
        raise ValueError("the render twin does not match the plant: the plant must hold "
                         "exactly the models of add_catching_cell_models")
    poses = builder.AddNamedSystem(
        "render_poses", MultibodyPositionToGeometryPose(twin, input_multibody_state=True))
    builder.Connect(plant.get_state_output_port(), poses.get_input_port())
    builder.Connect(poses.get_output_port(), scene_graph.get_source_pose_port(
        twin.get_source_id()))
    return RenderScene(scene_graph=scene_graph, twin_plant=twin)
