"""A drag flight integrated independently of drake_catch's own RK4, to check it against."""

from __future__ import annotations

import numpy as np

from drake_catch.frames import GRAVITY_M_S2, INTERCEPTION_PLANE_Z_M


def euler_crossing(state, k: float, h: float = 1e-5) -> tuple[np.ndarray, float]:
    """Where and when (from `state`) a body with drag constant `k` [1/m] crosses the plane.

    Semi-implicit Euler with a tiny step in the paper frame (Y up, travel along -Z).
    """
    p, v, t = np.array(state[:3], float), np.array(state[3:], float), 0.0
    while p[2] > INTERCEPTION_PLANE_Z_M:
        a = -k * np.linalg.norm(v) * v - np.array([0.0, GRAVITY_M_S2, 0.0])
        v = v + h * a
        p_next = p + h * v
        if p_next[2] <= INTERCEPTION_PLANE_Z_M:
            w = (p[2] - INTERCEPTION_PLANE_Z_M) / (p[2] - p_next[2])
            return p + w * (p_next - p), t + w * h
        p, t = p_next, t + h
    return p, t
