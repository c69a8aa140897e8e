"""BallisticPredictor: the paper's baseline least-squares fit of a ballistic curve.

The paper (section III.B) fits "a ballistic second degree curve to all available object
localization points from both the RGBD and radar sensor, using first degree least
squares regression", and reads the interception point off it "for a fixed depth value
of -0.4 m". Two readings, both over all track points of both sensors, unweighted:

- `time` (the default): against time, first degree in X and Z, second degree in Y
  with gravity known (y = b0 + b1 t - g t^2 / 2); the intercept is where the fit
  crosses Z = -0.4 m;
- `depth`: the curve in space, Y second degree in the depth Z (its curvature free)
  and X first degree in Z, evaluated at Z = -0.4 m; the arrival time from a first
  degree fit of Z against time.

Both ignore drag, as the paper's model does.
"""

from __future__ import annotations

import numpy as np

from drake_catch.contracts import Track
from drake_catch.frames import GRAVITY_M_S2, GRAVITY_P_M_S2, INTERCEPTION_PLANE_Z_M
from drake_catch.prediction.track_predictor import TrackPredictor
from drake_catch.scenario import PredictorConfig


def fit_ballistic(track: Track) -> tuple[np.ndarray, np.ndarray, float] | None:
    """Position and velocity at the first detection's time t0, and t0; None if degenerate."""
    t0 = track.detections[0].capture_time_s
    t = np.array([d.capture_time_s - t0 for d in track.detections])
    p = np.array([d.position_m for d in track.detections])
    if np.ptp(t) <= 0:
        return None
    A = np.column_stack([np.ones_like(t), t])
    y_without_gravity = p[:, 1] + 0.5 * GRAVITY_M_S2 * t * t
    rhs = np.column_stack([p[:, 0], y_without_gravity, p[:, 2]])
    coefficients, *_ = np.linalg.lstsq(A, rhs, rcond=None)
    return coefficients[0], coefficients[1], t0


def drag_free_state_after(p0: np.ndarray, v0: np.ndarray, dt_s: float):
    """Position and velocity of the drag-free flight (p0, v0) after dt_s [s]."""
    return p0 + v0 * dt_s + 0.5 * GRAVITY_P_M_S2 * dt_s**2, v0 + GRAVITY_P_M_S2 * dt_s


def robust_ballistic_fit(track: Track, rounds: int = 3, floor_m: float = 0.25):
    """fit_ballistic over the inliers only (ours, not the paper's).

    Points whose residual exceeds three times the median residual (at least `floor_m`)
    are dropped and the fit repeated. Returns the fit and the inlier mask; None if too
    few points remain.
    """
    keep = np.ones(len(track.detections), bool)
    fit = None
    for _ in range(rounds):
        inliers = Track(tuple(d for d, k in zip(track.detections, keep) if k))
        if len(inliers.detections) < 3:
            return None
        fit = fit_ballistic(inliers)
        if fit is None:
            return None
        p0, v0, t0 = fit
        t = np.array([d.capture_time_s - t0 for d in track.detections])
        model = (p0[None, :] + t[:, None] * v0[None, :]
                 - 0.5 * GRAVITY_M_S2 * np.outer(t * t, [0.0, 1.0, 0.0]))
        residual = np.linalg.norm(np.array([d.position_m for d in track.detections]) - model,
                                  axis=1)
        threshold = max(3.0 * float(np.median(residual[keep])), floor_m)
        keep = residual <= threshold
    return fit, keep


def ballistic_intercept(track: Track) -> tuple[tuple[float, float], float] | None:
    fit = fit_ballistic(track)
    if fit is None:
        return None
    p0, v0, t0 = fit
    if v0[2] >= 0:
        return None  # not coming toward the robot
    t_cross = (INTERCEPTION_PLANE_Z_M - p0[2]) / v0[2]
    x = p0[0] + v0[0] * t_cross
    y = p0[1] + v0[1] * t_cross - 0.5 * GRAVITY_M_S2 * t_cross * t_cross
    return (float(x), float(y)), t0 + float(t_cross)


def depth_curve_intercept(track: Track) -> tuple[tuple[float, float], float] | None:
    """The `depth` reading: Y(Z) second degree, X(Z) first, Z(t) first; None if degenerate.

    The crossing must lie ahead of the points (Z decreasing in time) and the depths must
    span enough to fit a curvature (three distinct values).
    """
    t = np.array([d.capture_time_s for d in track.detections])
    p = np.array([d.position_m for d in track.detections])
    if len(p) < 3 or np.ptp(t) <= 0 or len(np.unique(p[:, 2])) < 3:
        return None
    z = p[:, 2]
    z_of_t = np.polynomial.polynomial.polyfit(t - t[0], z, 1)
    if z_of_t[1] >= 0:
        return None  # not coming toward the robot
    plane = INTERCEPTION_PLANE_Z_M
    y = np.polynomial.polynomial.polyval(plane, np.polynomial.polynomial.polyfit(z, p[:, 1], 2))
    x = np.polynomial.polynomial.polyval(plane, np.polynomial.polynomial.polyfit(z, p[:, 0], 1))
    arrival = t[0] + (plane - z_of_t[0]) / z_of_t[1]
    return (float(x), float(y)), float(arrival)


BALLISTIC_CURVES = {"time": ballistic_intercept, "depth": depth_curve_intercept}


def make_ballistic_predictor(config: PredictorConfig) -> TrackPredictor:
    """The paper's least-squares ballistic fit, refitted on every new detection."""
    return TrackPredictor("ballistic", config, BALLISTIC_CURVES[config.ballistic_curve])


def build_ballistic_predictor(context) -> TrackPredictor:
    """The registry's factory (drake_catch.registry)."""
    return make_ballistic_predictor(context.scenario.predictor)


def offline_ballistic(drag_per_m: float, min_points: int):
    """The registry's offline estimator: the fit on a track (it knows no drag)."""
    return ballistic_intercept
