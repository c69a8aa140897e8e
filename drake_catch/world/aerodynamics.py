"""Quadratic air drag on a thrown body, and its flight integrated forward.

Drag law (docs/sources.md, "A thrown plush toy"): F = -1/2 rho Cd A |v| v. At Reynolds
numbers near 8e4, Cd is nearly flat, so a constant Cd is the right model. The same
law drives the plant (AirDrag), the thrower's aim and the oracle's prediction.
Flight functions work in the paper frame, where gravity is -Y.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from drake_catch.frames import GRAVITY_M_S2
from drake_catch.scenario import AerodynamicsConfig, Scenario
from drake_catch.world.models import thrown_object_mass_kg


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


def nominal_drag_per_m(scenario: Scenario) -> float:
    """The scenario's drag k for its thrown object [1/m].

    Its aerodynamics over the mass that the object's model file gives: the plant, the
    thrower, the oracle, the judge and every learning or recorded-throw tool use it.
    """
    mass_kg = thrown_object_mass_kg(scenario.throw.object)
    return drag_constant_per_m(scenario.aerodynamics, mass_kg)


State = tuple[float, float, float, float, float, float]


def _acceleration(vx: float, vy: float, vz: float, k: float) -> tuple[float, float, float]:
    c = k * math.sqrt(vx * vx + vy * vy + vz * vz)
    return -c * vx, -GRAVITY_M_S2 - c * vy, -c * vz


def _rk4_step(s: State, k: float, h: float) -> State:
    """One classical RK4 step, in scalars because the oracle runs it at 1 kHz.

    The acceleration depends on the velocity only, so each stage needs only velocities.
    """
    x, y, z, vx, vy, vz = s
    h2 = 0.5 * h
    ax1, ay1, az1 = _acceleration(vx, vy, vz, k)
    vx2, vy2, vz2 = vx + h2 * ax1, vy + h2 * ay1, vz + h2 * az1
    ax2, ay2, az2 = _acceleration(vx2, vy2, vz2, k)
    vx3, vy3, vz3 = vx + h2 * ax2, vy + h2 * ay2, vz + h2 * az2
    ax3, ay3, az3 = _acceleration(vx3, vy3, vz3, k)
    vx4, vy4, vz4 = vx + h * ax3, vy + h * ay3, vz + h * az3
    ax4, ay4, az4 = _acceleration(vx4, vy4, vz4, k)
    h6 = h / 6.0
    return (
        x + h6 * (vx + 2 * vx2 + 2 * vx3 + vx4),
        y + h6 * (vy + 2 * vy2 + 2 * vy3 + vy4),
        z + h6 * (vz + 2 * vz2 + 2 * vz3 + vz4),
        vx + h6 * (ax1 + 2 * ax2 + 2 * ax3 + ax4),
        vy + h6 * (ay1 + 2 * ay2 + 2 * ay3 + ay4),
        vz + h6 * (az1 + 2 * az2 + 2 * az3 + az4),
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
