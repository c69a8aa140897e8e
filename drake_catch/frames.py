"""The paper's frame, the cell's layout, and conversions to Drake's z-up world.

The paper (Catal et al., Fig. 2; docs/sources.md, "The paper") uses X horizontal, Y
vertical, Z depth, and puts the interception plane at Z = -0.4 m. Our reading: the
frame's origin is at the sensors, Y points up and Z points toward the thrower, so the
basket works 40 cm behind the sensors. X completes a right-handed frame (X = Y x Z).

Drake's world W: z up, x from the robot toward the thrower, origin on the floor below
the robot's base. Hence paper Z = world +x, paper Y = world +z, paper X = world +y.
Every user-facing number (intercepts, miss distances, reports) is in the paper frame.
"""

from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

# Interception plane of the paper: Z = -0.4 m in the paper frame.
INTERCEPTION_PLANE_Z_M = -0.4

# Standard gravity [m/s^2].
GRAVITY_M_S2 = 9.81

# The Panda's base (panda_link0) on top of the pedestal, in world [m].
ROBOT_BASE_IN_WORLD_M = np.array([0.0, 0.0, 0.75])

# Origin of the paper frame (the sensors) in world [m]: 1.0 m in front of the robot's
# base toward the thrower, 1.10 m above the floor. The interception plane is then at
# world x = 0.6 m, where the Panda reaches the home with its joints mid-range.
PAPER_ORIGIN_IN_WORLD_M = np.array([1.0, 0.0, 1.10])

# Columns: paper X, Y, Z axes expressed in world.
_R_WP = RotationMatrix(np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]))
_R_PW = _R_WP.inverse()

# Pose of the paper frame P in world W.
X_WP = RigidTransform(_R_WP, PAPER_ORIGIN_IN_WORLD_M)
X_PW = X_WP.inverse()

# Gravity in the paper frame [m/s^2].
GRAVITY_P_M_S2 = np.array([0.0, -GRAVITY_M_S2, 0.0])


def paper_to_world_point(p_P: np.ndarray) -> np.ndarray:
    """Position measured in the paper frame -> the same point in world [m]."""
    return X_WP @ np.asarray(p_P, dtype=float)


def world_to_paper_point(p_W: np.ndarray) -> np.ndarray:
    """Position in world -> the same point in the paper frame [m]."""
    return X_PW @ np.asarray(p_W, dtype=float)


def paper_to_world_vector(v_P: np.ndarray) -> np.ndarray:
    """Free vector (velocity, force, direction) from paper axes to world axes."""
    return _R_WP @ np.asarray(v_P, dtype=float)


def world_to_paper_vector(v_W: np.ndarray) -> np.ndarray:
    """Free vector from world axes to paper axes."""
    return _R_PW @ np.asarray(v_W, dtype=float)


def plane_point_to_world(xy_P: np.ndarray) -> np.ndarray:
    """A point (X, Y) of the interception plane -> world [m]."""
    x, y = np.asarray(xy_P, dtype=float)
    return paper_to_world_point(np.array([x, y, INTERCEPTION_PLANE_Z_M]))
