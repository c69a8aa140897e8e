"""The thrower: a person who aims Piglet at the basket, drawn from a seeded generator.

Model. The person stands at `distance_m` in front of the interception plane, releases
at about 1.5 m height, and aims at a point on the plane scattered around the basket's
home (normal, truncated). They throw with a time of flight drawn from the paper's
Table I, and with a launch velocity that actually reaches the aim point in that time
under gravity and drag (the practised thrower "knows" the toy). So the simulated times
of flight follow the paper's distribution and the crossings scatter as configured.

Flight times. The paper gives min, median and max per distance. We draw from the
two-piece uniform through those three numbers: the least-informative distribution
that reproduces them exactly. Between the two paper distances each quantile is
interpolated linearly; outside, the nearest row is scaled by sqrt(d / d_row), as the
flight time of a lob at a fixed angle scales.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from drake_catch.frames import INTERCEPTION_PLANE_Z_M
from drake_catch.scenario import FlightTimeQuantiles, ThrowConfig
from drake_catch.world.aerodynamics import solve_launch_velocity


@dataclass(frozen=True)
class Throw:
    """Piglet's state at release (t = 0), in the paper frame, and what was intended."""

    seed: int
    distance_m: float
    position_m: np.ndarray
    velocity_m_s: np.ndarray
    # Orientation as a unit quaternion (w, x, y, z) of Piglet in the paper frame.
    orientation_wxyz: np.ndarray
    angular_velocity_rad_s: np.ndarray
    intended_flight_time_s: float
    aim_xy_m: np.ndarray


def flight_time_quantiles(distance_m: float,
                          table: list[FlightTimeQuantiles]) -> tuple[float, float, float]:
    """(min, median, max) flight time at `distance_m` from the paper's table [s]."""
    rows = sorted(table, key=lambda r: r.distance_m)

    def as_tuple(row: FlightTimeQuantiles, scale: float = 1.0) -> tuple[float, float, float]:
        return (row.min_s * scale, row.median_s * scale, row.max_s * scale)

    if distance_m <= rows[0].distance_m:
        return as_tuple(rows[0], math.sqrt(distance_m / rows[0].distance_m))
    if distance_m >= rows[-1].distance_m:
        return as_tuple(rows[-1], math.sqrt(distance_m / rows[-1].distance_m))
    for lo, hi in zip(rows, rows[1:]):
        if lo.distance_m <= distance_m <= hi.distance_m:
            w = (distance_m - lo.distance_m) / (hi.distance_m - lo.distance_m)
            a, b = as_tuple(lo), as_tuple(hi)
            return tuple((1 - w) * x + w * y for x, y in zip(a, b))
    raise AssertionError("unreachable")


def sample_flight_time(quantiles: tuple[float, float, float], rng: np.random.Generator) -> float:
    """A draw from the two-piece uniform with the given (min, median, max)."""
    low, median, high = quantiles
    u = rng.uniform()
    if u < 0.5:
        return low + (median - low) * (u / 0.5)
    return median + (high - median) * ((u - 0.5) / 0.5)


def _truncated_normal(rng: np.random.Generator, std: float, limit_sigma: float) -> float:
    if std == 0:
        return 0.0
    while True:
        x = rng.normal()
        if abs(x) <= limit_sigma:
            return std * x


def _random_quaternion(rng: np.random.Generator) -> np.ndarray:
    q = rng.normal(size=4)
    return q / np.linalg.norm(q)


def sample_throw(config: ThrowConfig, distance_m: float, home_xy_m: np.ndarray,
                 drag_constant_per_m: float, seed: int) -> Throw:
    """One throw from `distance_m`, reproducible from `seed`."""
    rng = np.random.default_rng(seed)
    flight_time_s = sample_flight_time(
        flight_time_quantiles(distance_m, config.flight_times), rng)
    aim = np.asarray(home_xy_m, dtype=float) + np.array([
        _truncated_normal(rng, config.aim_x_std_m, config.aim_truncation_sigma),
        _truncated_normal(rng, config.aim_y_std_m, config.aim_truncation_sigma),
    ])
    release = np.array([
        rng.normal(0.0, config.release_x_std_m),
        config.release_y_m + rng.normal(0.0, config.release_y_std_m),
        INTERCEPTION_PLANE_Z_M + distance_m,
    ])
    target = np.array([aim[0], aim[1], INTERCEPTION_PLANE_Z_M])
    velocity = solve_launch_velocity(release, target, flight_time_s, drag_constant_per_m)
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    spin = config.spin_median_rad_s * math.exp(rng.normal(0.0, config.spin_log_std))
    return Throw(
        seed=seed,
        distance_m=distance_m,
        position_m=release,
        velocity_m_s=velocity,
        orientation_wxyz=_random_quaternion(rng),
        angular_velocity_rad_s=spin * axis,
        intended_flight_time_s=flight_time_s,
        aim_xy_m=aim,
    )
