"""How fast the Panda can move its basket in the interception plane from a posture.

Franka's Cartesian limits (1.7 m/s, 13 m/s^2) hold for the flange, but the basket only
gets them where the joints allow: each joint has its own speed and acceleration limit
(docs/sources.md), and the basket's orientation must be held while it moves. From a
posture q, the fastest basket speed along a direction d in the plane is the largest
alpha with J_v(q) qdot = alpha d, J_w(q) qdot = 0 (or only the rotation off the basket's
axis held, when its spin is free), |qdot_i| <= limit_i: a linear programme. The same
with the acceleration limits gives the acceleration at rest (the qdot-dependent term
J' qdot is zero there). In the default "centred" home posture, along X, they are
0.77 m/s and 5.3 m/s^2, well under the Cartesian limits the controller assumes
(benchmarks/arm_reach.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.solvers import MathematicalProgram, Solve

from drake_catch.control.diff_ik import PANDA_ACCELERATION_LIMITS_RAD_S2
from drake_catch.frames import paper_to_world_vector
from drake_catch.world.models import BASKET_CENTER_FRAME

# In-plane directions tried: every 45 degrees (a direction and its opposite give the
# same answer, by symmetry of the limits).
_DIRECTIONS = tuple(np.array([math.cos(a), math.sin(a), 0.0])
                    for a in np.linspace(0.0, math.pi, 4, endpoint=False))


@dataclass(frozen=True)
class PlaneReach:
    """The slowest direction's basket speed and acceleration from rest [m/s, m/s^2]."""

    speed_m_s: float
    acceleration_m_s2: float


def _largest_scale(J_v: np.ndarray, J_held: np.ndarray, direction_W: np.ndarray,
                   limits: np.ndarray) -> float:
    """Max alpha: J_v x = alpha d, J_held x = 0, |x| <= limits (a linear programme)."""
    prog = MathematicalProgram()
    x = prog.NewContinuousVariables(len(limits), "x")
    alpha = prog.NewContinuousVariables(1, "alpha")[0]
    # [J_v, -d; J_held, 0] [x; alpha] = 0
    A = np.vstack([np.hstack([J_v, -np.reshape(direction_W, (3, 1))]),
                   np.hstack([J_held, np.zeros((len(J_held), 1))])])
    prog.AddLinearEqualityConstraint(A, np.zeros(len(A)), np.append(x, alpha))
    prog.AddBoundingBoxConstraint(-limits, limits, x)
    prog.AddBoundingBoxConstraint(0.0, np.inf, alpha)
    prog.AddLinearCost(-alpha)
    result = Solve(prog)
    return float(result.GetSolution(alpha)) if result.is_success() else 0.0


def plane_reach(plant: MultibodyPlant, q: np.ndarray, velocity_limits: np.ndarray,
                free_spin: bool, directions_P=_DIRECTIONS) -> PlaneReach:
    """The basket's speed and acceleration along its slowest in-plane direction at q.

    `directions_P` are the unit vectors tried, in the paper frame.
    """
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    frame = plant.GetFrameByName(BASKET_CENTER_FRAME)
    J = plant.CalcJacobianSpatialVelocity(context, JacobianWrtVariable.kV, frame,
                                          [0.0, 0.0, 0.0], plant.world_frame(),
                                          plant.world_frame())
    J_w, J_v = J[:3], J[3:]
    if free_spin:  # hold only the rotation that tilts the basket's axis
        R_WC = frame.CalcPoseInWorld(context).rotation().matrix()
        J_w = R_WC[:, :2].T @ J_w
    speed = acceleration = math.inf
    for direction in directions_P:
        d_W = paper_to_world_vector(np.asarray(direction, dtype=float))
        speed = min(speed, _largest_scale(J_v, J_w, d_W, velocity_limits))
        acceleration = min(acceleration, _largest_scale(J_v, J_w, d_W,
                                                        PANDA_ACCELERATION_LIMITS_RAD_S2))
    return PlaneReach(speed, acceleration)


# The in-plane directions of a reach table: every 22.5 degrees over a half turn.
TABLE_DIRECTIONS = 8


def reach_table(plant: MultibodyPlant, q: np.ndarray, velocity_limits: np.ndarray,
                free_spin: bool) -> tuple[PlaneReach, ...]:
    """The basket's reach from q along each table direction (i * 180 / n degrees from X)."""
    angles = np.linspace(0.0, math.pi, TABLE_DIRECTIONS, endpoint=False)
    return tuple(plane_reach(plant, q, velocity_limits, free_spin,
                             (np.array([math.cos(a), math.sin(a), 0.0]),)) for a in angles)


def reach_along(table: tuple[PlaneReach, ...], direction_xy: np.ndarray) -> PlaneReach:
    """The table's entry nearest an in-plane direction (or its opposite: the same limits)."""
    angle = math.atan2(float(direction_xy[1]), float(direction_xy[0])) % math.pi
    return table[round(angle / (math.pi / len(table))) % len(table)]

