"""The Panda's home posture, found with inverse kinematics away from limits.

The basket centre must sit at its home on the interception plane with its axis
tilted toward the thrower. Among the postures that do that, we take the one closest
to the middle of every joint's range, from several starts, and check it keeps a
margin to every limit and a well-conditioned Jacobian (so differential IK does not
report "stuck" at the first command).
"""

from __future__ import annotations

import functools
import math

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.solvers import Solve

from drake_catch.frames import paper_to_world_vector, plane_point_to_world
from drake_catch.scenario import ScenarioError
from drake_catch.world.models import BASKET_CENTER_FRAME, add_robot

# Keep this far from every joint limit at home [rad].
HOME_LIMIT_MARGIN_RAD = 0.3
# Seeds for the IK: Franka's "ready" posture with the wrist turned up, and variants.
_INITIAL_GUESSES = (
    (0.0, -0.3, 0.0, -2.2, 0.0, 2.6, 0.785),
    (0.0, 0.2, 0.0, -1.8, 0.0, 3.0, 0.785),
    (0.0, -0.6, 0.0, -2.6, 0.0, 2.2, 0.0),
    (0.3, -0.2, -0.3, -2.0, 0.3, 2.4, 0.785),
)


def basket_axis_world(tilt_deg: float) -> np.ndarray:
    """Unit axis of the basket opening: up, tilted toward the thrower by tilt_deg."""
    tilt = math.radians(tilt_deg)
    return paper_to_world_vector(np.array([0.0, math.cos(tilt), math.sin(tilt)]))


def make_robot_plant() -> tuple[MultibodyPlant, object]:
    """A plant with only the Panda and basket: for IK and as the controllers' model."""
    plant = MultibodyPlant(time_step=0.0)
    instances = add_robot(plant)
    plant.Finalize()
    return plant, instances


@functools.lru_cache(maxsize=16)
def solve_home_posture(home_x_m: float, home_y_m: float, tilt_deg: float) -> tuple[float, ...]:
    """Joint positions that put the basket centre at (X, Y) on the plane, tilted."""
    plant, _ = make_robot_plant()
    frame = plant.GetFrameByName(BASKET_CENTER_FRAME)
    target = plane_point_to_world(np.array([home_x_m, home_y_m]))
    axis = basket_axis_world(tilt_deg)
    lower = plant.GetPositionLowerLimits() + HOME_LIMIT_MARGIN_RAD
    upper = plant.GetPositionUpperLimits() - HOME_LIMIT_MARGIN_RAD
    middle = 0.5 * (lower + upper)
    best, best_cost = None, math.inf
    for guess in _INITIAL_GUESSES:
        ik = InverseKinematics(plant, with_joint_limits=False)
        q = ik.q()
        ik.prog().AddBoundingBoxConstraint(lower, upper, q)
        ik.AddPositionConstraint(frame, [0, 0, 0], plant.world_frame(), target - 1e-4,
                                 target + 1e-4)
        ik.AddAngleBetweenVectorsConstraint(frame, [0, 0, 1], plant.world_frame(), axis,
                                            0.0, math.radians(0.1))
        ik.prog().AddQuadraticErrorCost(np.eye(7), middle, q)
        ik.prog().SetInitialGuess(q, np.asarray(guess))
        result = Solve(ik.prog())
        if not result.is_success():
            continue
        solution = result.GetSolution(q)
        cost = float(np.sum((solution - middle) ** 2)) - 0.1 * manipulability(plant, solution)
        if cost < best_cost:
            best, best_cost = solution, cost
    if best is None:
        raise ScenarioError(
            f"robot.home_xy_m = [{home_x_m}, {home_y_m}] with basket_tilt_deg = {tilt_deg}: "
            "the Panda cannot reach that home while keeping 0.3 rad from its joint limits")
    return tuple(float(v) for v in best)


def manipulability(plant: MultibodyPlant, q: np.ndarray) -> float:
    """Smallest singular value of the basket centre's spatial Jacobian."""
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    frame = plant.GetFrameByName(BASKET_CENTER_FRAME)
    J = plant.CalcJacobianSpatialVelocity(context, JacobianWrtVariable.kV, frame, [0, 0, 0],
                                          plant.world_frame(), plant.world_frame())
    return float(np.linalg.svd(J, compute_uv=False)[-1])


def basket_pose_at(plant: MultibodyPlant, q: np.ndarray) -> RigidTransform:
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    return plant.GetFrameByName(BASKET_CENTER_FRAME).CalcPoseInWorld(context)
