"""A small diagram for sensor tests: the cell's static world, Piglet, the D435 and the
colour filter, with the true camera pose believed (no calibration error)."""

from dataclasses import dataclass

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from drake_catch.frames import X_WP
from drake_catch.perception.colour_filter import ColourFilterLocalizer
from drake_catch.scenario import DepthCameraConfig, PerceptionConfig
from drake_catch.sensors.camera import add_rgbd_sensor
from drake_catch.sensors.camera_model import CameraModel
from drake_catch.world.models import add_cell, add_piglet
from drake_catch.world.mounting import camera_mount


@dataclass
class CameraRig:
    simulator: Simulator
    plant: object
    camera: CameraModel
    localizer: ColourFilterLocalizer
    X_PC: RigidTransform

    def detect(self, p_P, v_P=(0.0, 0.0, 0.0), seed=0):
        """Places Piglet (held still by its velocity only for the blur model), captures
        one frame at t = 0 and returns the colour filter's output."""
        context = self.simulator.get_mutable_context()
        context.SetTime(0.0)
        self.camera.set_seed(self.camera.GetMyMutableContextFromRoot(context), seed)
        plant_context = self.plant.GetMyMutableContextFromRoot(context)
        piglet = self.plant.GetBodyByName("piglet")
        self.plant.SetFreeBodyPose(plant_context, piglet, X_WP @ RigidTransform(p_P))
        self.plant.SetFreeBodySpatialVelocity(
            plant_context, piglet,
            SpatialVelocity(w=[0, 0, 0], v=X_WP.rotation() @ np.asarray(v_P, float)))
        self.simulator.Initialize()
        self.simulator.AdvanceTo(1e-4)
        frame = self.camera.GetOutputPort("frame").Eval(
            self.camera.GetMyContextFromRoot(context))
        return self.localizer.locate(frame), frame


def make_camera_rig(camera: DepthCameraConfig | None = None, latency: bool = False) -> CameraRig:
    """The rig; without `latency`, a frame is available at its capture time."""
    camera = camera or DepthCameraConfig()
    camera.latency = latency
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(
        MultibodyPlantConfig(time_step=0.001, use_sampled_output_ports=False), builder)
    instance = add_piglet(plant)
    add_cell(plant)
    plant.mutable_gravity_field().set_gravity_vector([0, 0, 0])
    plant.Finalize()
    piglet = plant.GetBodyByName("piglet", instance)
    rgbd = add_rgbd_sensor(builder, scene_graph, camera)
    X_PC = camera_mount(camera)
    model = builder.AddSystem(CameraModel(camera, X_WP @ X_PC, piglet.index(),
                                          int(piglet.index())))
    builder.Connect(rgbd.color_image_output_port(), model.GetInputPort("color_image"))
    builder.Connect(rgbd.depth_image_32F_output_port(), model.GetInputPort("depth_image_32f"))
    builder.Connect(rgbd.label_image_output_port(), model.GetInputPort("label_image"))
    builder.Connect(plant.get_body_poses_output_port(), model.GetInputPort("body_poses"))
    builder.Connect(plant.get_body_spatial_velocities_output_port(),
                    model.GetInputPort("body_spatial_velocities"))
    localizer = builder.AddSystem(ColourFilterLocalizer(PerceptionConfig(), camera, X_PC))
    builder.Connect(model.GetOutputPort("frame"), localizer.GetInputPort("frame"))
    diagram = builder.Build()
    return CameraRig(Simulator(diagram), plant, model, localizer, X_PC)
