"""Quadratic air drag on a thrown body, and its flight integrated forward.

Drag law (FACTS.md, "A thrown plush toy"): F = -1/2 rho Cd A |v| v. At Reynolds
numbers near 8e4, Cd is nearly flat, so a constant Cd is the right model. The same
law drives the plant (AirDrag), the thrower's aim and the oracle's prediction.
Flight functions work in the paper frame, where gravity is -Y.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from drake_catch.frames import GRAVITY_M_S2
from drake_catch.scenario import AerodynamicsConfig


def drag_force_N(velocity_m_s: np.ndarray, config: AerodynamicsConfig) -> np.ndarray:
    """Aerodynamic force on a body moving at `velocity_m_s` through still air [N]."""
    v = np.asarray(velocity_m_s, dtype=float)
    scale = 0.5 * config.air_density_kg_m3 * config.drag_coefficient * config.reference_area_m2
    return -scale * np.linalg.norm(v) * v


def drag_constant_per_m(config: AerodynamicsConfig, mass_kg: float) -> float:
    """K = rho Cd A / (2 m), so that the drag deceleration is k |v| v [1/m]."""
    return (
        0.5 * config.air_density_kg_m3 * config.drag_coefficient
        * config.reference_area_m2 / mass_kg
    )


State = tuple[float, float, float, float, float, float]


def _derivative(s: State, k: float) -> State:
    x, y, z, vx, vy, vz = s
    speed = math.sqrt(vx * vx + vy * vy + vz * vz)
    return (vx, vy, vz, -k * speed * vx, -GRAVITY_M_S2 - k * speed * vy, -k * speed * vz)


def _rk4_step(s: State, k: float, h: float) -> State:
    k1 = _derivative(s, k)
    k2 = _derivative(tuple(a + 0.5 * h * b for a, b in zip(s, k1)), k)
    k3 = _derivative(tuple(a + 0.5 * h * b for a, b in zip(s, k2)), k)
    k4 = _derivative(tuple(a + h * b for a, b in zip(s, k3)), k)
    return tuple(
        a + h / 6.0 * (b1 + 2 * b2 + 2 * b3 + b4)
        for a, b1, b2, b3, b4 in zip(s, k1, k2, k3, k4)
    )


def propagate(p_P: np.ndarray, v_P: np.ndarray, k: float, duration_s: float,
              step_s: float = 0.005) -> tuple[np.ndarray, np.ndarray]:
    """Position and velocity after `duration_s` of drag flight (RK4)."""
    s: State = (*map(float, p_P), *map(float, v_P))
    steps = max(1, math.ceil(duration_s / step_s))
    h = duration_s / steps
    for _ in range(steps):
        s = _rk4_step(s, k, h)
    return np.array(s[:3]), np.array(s[3:])


@dataclass(frozen=True)
class PlaneCrossing:
    """Where and after how long a flight crosses a plane of constant depth Z."""

    time_to_cross_s: float
    position_m: np.ndarray
    velocity_m_s: np.ndarray


def propagate_to_plane(p_P: np.ndarray, v_P: np.ndarray, k: float, plane_z_m: float,
                       max_time_s: float = 3.0, step_s: float = 0.005,
                       floor_y_m: float | None = None) -> PlaneCrossing | None:
    """Integrates a drag flight until it crosses Z = plane_z_m moving toward -Z.

    Returns None if it does not cross within max_time_s (moving away, too slow) or
    falls below floor_y_m first. The crossing time is refined by secant steps of RK4
    from the last state before the plane, so it is as exact as the integrator.
    """
    s: State = (*map(float, p_P), *map(float, v_P))
    if s[2] <= plane_z_m:
        return None
    t = 0.0
    while t < max_time_s:
        nxt = _rk4_step(s, k, step_s)
        if nxt[2] <= plane_z_m:
            h = _secant_crossing(s, k, plane_z_m, step_s)
            hit = _rk4_step(s, k, h)
            return PlaneCrossing(t + h, np.array(hit[:3]), np.array(hit[3:]))
        if floor_y_m is not None and nxt[1] < floor_y_m:
            return None
        s, t = nxt, t + step_s
    return None


def _secant_crossing(s: State, k: float, plane_z_m: float, h_max: float) -> float:
    """The sub-step h in [0, h_max] where one RK4 step of size h lands on the plane."""
    lo, hi = 0.0, h_max
    f_lo, f_hi = s[2] - plane_z_m, _rk4_step(s, k, h_max)[2] - plane_z_m
    h = hi
    for _ in range(30):
        if f_hi == f_lo:
            break
        h = hi - f_hi * (hi - lo) / (f_hi - f_lo)
        h = min(max(h, 0.0), h_max)
        f = _rk4_step(s, k, h)[2] - plane_z_m
        if abs(f) < 1e-12:
            break
        lo, f_lo, hi, f_hi = hi, f_hi, h, f
    return h


def solve_launch_velocity(p0_P: np.ndarray, target_P: np.ndarray, flight_time_s: float,
                          k: float, tolerance_m: float = 1e-7) -> np.ndarray:
    """The launch velocity that carries a drag flight from p0 to target in flight_time_s.

    Newton's method on the three velocity components, with a finite-difference
    Jacobian, starting from the drag-free solution. Raises ValueError if it fails.
    """
    p0 = np.asarray(p0_P, dtype=float)
    target = np.asarray(target_P, dtype=float)
    gravity = np.array([0.0, -GRAVITY_M_S2, 0.0])
    v = (target - p0) / flight_time_s - 0.5 * gravity * flight_time_s
    for _ in range(50):
        residual = propagate(p0, v, k, flight_time_s)[0] - target
        if np.linalg.norm(residual) < tolerance_m:
            return v
        jacobian = np.empty((3, 3))
        for j in range(3):
            dv = np.zeros(3)
            dv[j] = 1e-6
            jacobian[:, j] = (propagate(p0, v + dv, k, flight_time_s)[0] - target - residual) / 1e-6
        v = v - np.linalg.solve(jacobian, residual)
    raise ValueError(
        f"no launch velocity reaches {target.round(3).tolist()} in {flight_time_s:.3f} s")
