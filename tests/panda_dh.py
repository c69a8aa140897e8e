"""Franka's published DH table, limits and inertials, written out independently of
drake_catch/world/model_files.py, and the forward kinematics they give."""

import math

import numpy as np

DH_A = [0, 0, 0, 0.0825, -0.0825, 0, 0.088]
DH_D = [0.333, 0, 0.316, 0, 0.384, 0, 0]
DH_ALPHA = [0, -math.pi / 2, math.pi / 2, math.pi / 2, -math.pi / 2, math.pi / 2, math.pi / 2]
FLANGE_D = 0.107
Q_MIN = [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973]
Q_MAX = [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973]
V_MAX = [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]
TAU_MAX = [87, 87, 87, 87, 12, 12, 12]
# Reflected inertia of each joint's drive, Franka's FR3 figures [kg m^2].
REFLECTED_INERTIA = [0.605721456, 0.605721456, 0.462474144, 0.462474144,
                     0.205544064, 0.205544064, 0.205544064]
# Gaz et al. 2019 link masses [kg].
MASSES = [4.970684, 0.646926, 3.228604, 3.587895, 1.225946, 1.666555, 0.735522]


def craig_transform(a, d, alpha, theta):
    """Modified DH: RotX(alpha) TransX(a) RotZ(theta) TransZ(d)."""
    ca, sa, ct, st = math.cos(alpha), math.sin(alpha), math.cos(theta), math.sin(theta)
    return np.array([
        [ct, -st, 0, a],
        [st * ca, ct * ca, -sa, -d * sa],
        [st * sa, ct * sa, ca, d * ca],
        [0, 0, 0, 1],
    ])


def dh_forward_kinematics(q):
    T = np.eye(4)
    for i in range(7):
        T = T @ craig_transform(DH_A[i], DH_D[i], DH_ALPHA[i], q[i])
    return T @ craig_transform(0, FLANGE_D, 0, 0)
