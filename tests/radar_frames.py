"""The radar model's frames of a point coming at it, for the tests of the radar's formats."""

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity
from pydrake.systems.analysis import Simulator

from drake_catch.contracts import RadarFrame
from drake_catch.scenario import RadarConfig
from drake_catch.sensors.radar import RadarModel

CONFIG = RadarConfig()


def simulated_frames(count: int = 12) -> list[RadarFrame]:
    """Frames of the radar model watching a point coming at it from 5 m at 7 m/s."""
    model = RadarModel(CONFIG, RigidTransform(), piglet_body_index=0)
    simulator = Simulator(model)
    context = simulator.get_mutable_context()
    model.GetInputPort("reflectors").FixValue(context, [])
    model.GetInputPort("body_spatial_velocities").FixValue(
        context, [SpatialVelocity(np.zeros(3), np.array([0.3, -7.0, 1.2]))])
    frames = []
    for k in range(count):
        t = k / CONFIG.fps
        model.GetInputPort("body_poses").FixValue(
            context, [RigidTransform([0.2 + 0.3 * t, 5.0 - 7.0 * t, 0.4 + 1.2 * t])])
        simulator.AdvanceTo(t + 0.5 / CONFIG.fps)
        frames.append(model.GetOutputPort("radar_frame").Eval(context))
    return frames
