"""Contact as the model files state it and as Drake simulates it: a collision geometry's
point-contact parameters, and a toy or ball dropped onto the bottom of an upright basket."""

import math
import re

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from drake_catch.assets import MODELS_DIR
from drake_catch.world.models import BASKET_CENTER_FRAME, BASKET_SDF, PIGLET_SDF

# Piglet's body sphere, in its link frame (models/piglet.sdf) [m].
BODY_SPHERE_CENTER_B = np.array([-0.015, 0.0, 0.0])
TENNIS_BALL_RADIUS_M = 0.0335  # models/tennis_ball.sdf


def collision_contact(path, geometry: str) -> tuple[float, float]:
    """A model file's point-contact stiffness and dissipation of one collision geometry."""
    text = path.read_text()
    block = text[text.index(f'<collision name="{geometry}"'):]
    k = float(re.search(r"<drake:point_contact_stiffness>([\d.e+]+)<", block).group(1))
    d = float(re.search(r"<drake:hunt_crossley_dissipation>([\d.e+]+)<", block).group(1))
    return k, d


def drop_onto_basket(speed_m_s: float, thrown: str = "piglet",
                     basket_sdf=BASKET_SDF) -> tuple[float, float]:
    """Drake drops Piglet (body sphere first) or a ball onto the bottom of an upright basket
    (the bare cup's bottom, or the padded cup's pad: both 0.10 m below the opening).

    Returns the rebound over the impact speed and the largest compression [m].
    """
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlant(MultibodyPlantConfig(
        time_step=0.001, discrete_contact_approximation="lagged"), builder)
    parser = Parser(plant)
    basket = parser.AddModels(str(basket_sdf))[0]
    parser.AddModels(str(PIGLET_SDF if thrown == "piglet" else MODELS_DIR / f"{thrown}.sdf"))
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName(BASKET_CENTER_FRAME, basket))
    plant.Finalize()
    simulator = Simulator(builder.Build())
    context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    piglet = plant.GetBodyByName(thrown)
    # Piglet snout up (link x along world z), so the body sphere lands first, under the
    # centre of mass. The bottom's inner face is 0.10 m below the opening's centre.
    if thrown == "piglet":
        R = RotationMatrix.MakeYRotation(-math.pi / 2)
        touching_z = -0.10 + 0.052 - (R @ BODY_SPHERE_CENTER_B)[2]
    else:
        R, touching_z = RotationMatrix(), -0.10 + TENNIS_BALL_RADIUS_M
    plant.SetFreeBodyPose(context, piglet, RigidTransform(R, [0, 0, touching_z + 1e-4]))
    plant.SetFreeBodySpatialVelocity(context, piglet, SpatialVelocity(
        w=np.zeros(3), v=[0, 0, -speed_m_s]))
    heights, speeds = [], []
    for step in range(1, 150):
        simulator.AdvanceTo(step * 0.001)
        heights.append(plant.EvalBodyPoseInWorld(context, piglet).translation()[2])
        speeds.append(plant.EvalBodySpatialVelocityInWorld(context, piglet).translational()[2])
    return max(speeds) / speed_m_s, touching_z - min(heights)
