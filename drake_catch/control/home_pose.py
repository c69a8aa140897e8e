"""The Panda's home posture, found with inverse kinematics away from limits.

The basket centre must sit at its home on the interception plane with its axis
tilted toward the thrower. Among the postures that do that, "centred" takes the one
closest to the middle of every joint's range, from several starts, with a margin to
every limit and a well-conditioned Jacobian (so differential IK does not report
"stuck" at the first command); "agile" takes the one from which the joints can move
the basket fastest in the plane (control/reach.py).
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

from drake_catch.control.reach import plane_reach
from drake_catch.frames import paper_to_world_vector, plane_point_to_world
from drake_catch.scenario import BasketMountConfig, ControllerConfig, ScenarioError
from drake_catch.world.models import BASKET_CENTER_FRAME, add_robot

# Keep this far from every joint limit at home [rad].
HOME_LIMIT_MARGIN_RAD = 0.3
# Franka's Cartesian limits (the controller's defaults), against which a posture's
# reach is judged.
_CARTESIAN_LIMITS = ControllerConfig()
# The agile search: random starts, and where around home the reach is judged: eight
# points 20 cm away (X) and 18 cm (Y), about two standard deviations of the crossings
# of the default thrower (v0.13.0:examples/results/sensors_vs_oracle_0.4) [m].
AGILE_RANDOM_STARTS = 40
AGILE_TEST_OFFSETS_M = tuple(
    (round(0.20 * math.cos(a), 4), round(0.18 * math.sin(a), 4))
    for a in np.linspace(0.0, 2 * math.pi, 8, endpoint=False))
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


def make_robot_plant(pad: str = "none") -> tuple[MultibodyPlant, object]:
    """The Panda and the rigid basket (`pad` in its cup) alone: IK's and the controllers' model."""
    plant = MultibodyPlant(time_step=0.0)
    instances = add_robot(plant, BasketMountConfig(kind="rigid", pad=pad))
    plant.Finalize()
    return plant, instances


def home_ik(plant: MultibodyPlant, target_W: np.ndarray, axis_W: np.ndarray,
            lower: np.ndarray, upper: np.ndarray, guess: np.ndarray,
            nominal: np.ndarray) -> np.ndarray | None:
    """A posture with the basket centre at target and its axis along axis, or None."""
    frame = plant.GetFrameByName(BASKET_CENTER_FRAME)
    ik = InverseKinematics(plant, with_joint_limits=False)
    q = ik.q()
    ik.prog().AddBoundingBoxConstraint(lower, upper, q)
    ik.AddPositionConstraint(frame, [0, 0, 0], plant.world_frame(), target_W - 1e-4,
                             target_W + 1e-4)
    ik.AddAngleBetweenVectorsConstraint(frame, [0, 0, 1], plant.world_frame(), axis_W,
                                        0.0, math.radians(0.1))
    ik.prog().AddQuadraticErrorCost(np.eye(7), nominal, q)
    ik.prog().SetInitialGuess(q, np.asarray(guess))
    result = Solve(ik.prog())
    return result.GetSolution(q) if result.is_success() else None


@functools.lru_cache(maxsize=16)
def solve_home_posture(home_x_m: float, home_y_m: float, tilt_deg: float,
                       posture: str = "centred", free_spin: bool = False,
                       velocity_limit_fraction: float = 0.9, pad: str = "none"
                       ) -> tuple[float, ...]:
    """Joint positions that put the basket centre at (X, Y) on the plane, tilted.

    posture "centred": closest to the middle of every joint's range, with a
    well-conditioned Jacobian. "agile": the posture from which the basket moves fastest
    in the plane under the joint limits (control/reach.py), judged at its slowest
    direction over home and eight points around it (AGILE_TEST_OFFSETS_M), where the
    basket goes for most throws; the search starts from the centred guesses and
    AGILE_RANDOM_STARTS seeded random ones, so it is the same on every run. `pad`: the
    cup's pad, which moves the basket centre out along the cup's axis.
    """
    plant, _ = make_robot_plant(pad)
    target = plane_point_to_world(np.array([home_x_m, home_y_m]))
    axis = basket_axis_world(tilt_deg)
    lower = plant.GetPositionLowerLimits() + HOME_LIMIT_MARGIN_RAD
    upper = plant.GetPositionUpperLimits() - HOME_LIMIT_MARGIN_RAD
    middle = 0.5 * (lower + upper)
    guesses = [np.asarray(g) for g in _INITIAL_GUESSES]
    if posture == "agile":
        rng = np.random.default_rng(0)
        guesses += [rng.uniform(lower, upper) for _ in range(AGILE_RANDOM_STARTS)]
    velocity_limits = velocity_limit_fraction * plant.GetVelocityUpperLimits()
    best, best_cost = None, math.inf
    for guess in guesses:
        nominal = middle if posture == "centred" else guess
        solution = home_ik(plant, target, axis, lower, upper, guess, nominal)
        if solution is None:
            continue
        if posture == "centred":
            cost = float(np.sum((solution - middle) ** 2)) - 0.1 * manipulability(plant,
                                                                                   solution)
        else:
            cost = -_agility(plant, solution, (home_x_m, home_y_m), axis, velocity_limits,
                             free_spin)
        if cost < best_cost:
            best, best_cost = solution, cost
    if best is None:
        raise ScenarioError(
            f"robot.home_xy_m = [{home_x_m}, {home_y_m}] with basket_tilt_deg = {tilt_deg}: "
            "the Panda cannot reach that home while keeping 0.3 rad from its joint limits")
    return tuple(float(v) for v in best)


def _agility(plant: MultibodyPlant, q_home: np.ndarray, home_xy_m, axis_W: np.ndarray,
             velocity_limits: np.ndarray, free_spin: bool) -> float:
    """The worst, over home and the test points, of min(speed / 1.7, acceleration / 13).

    A test point the arm cannot reach near this posture scores 0.
    """
    lower = plant.GetPositionLowerLimits()
    upper = plant.GetPositionUpperLimits()
    worst = math.inf
    for offset in ((0.0, 0.0), *AGILE_TEST_OFFSETS_M):
        point = np.asarray(home_xy_m) + np.asarray(offset)
        q = q_home if offset == (0.0, 0.0) else home_ik(
            plant, plane_point_to_world(point), axis_W, lower, upper, q_home, q_home)
        if q is None:
            return 0.0
        reach = plane_reach(plant, q, velocity_limits, free_spin)
        worst = min(worst, reach.speed_m_s / _CARTESIAN_LIMITS.max_speed_m_s,
                    reach.acceleration_m_s2 / _CARTESIAN_LIMITS.max_acceleration_m_s2)
    return worst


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
