"""EkfPredictor: a drag-aware extended Kalman filter over both sensors (ours).

State x = [p (3), v (3), k] in the paper frame, with dynamics p' = v,
v' = g - k |v| v (quadratic drag, k = rho Cd A / 2m), k' = white noise. Each detection
is fused with its own covariance (from the localiser's sensor model, or a default) and
gated by its Mahalanobis distance. The intercept comes from integrating the drag
dynamics forward from the filtered state. The filter reruns over the whole track on each
update, in capture-time order, so late-arriving detections are used where they belong.
This is how the best catching systems predict (DLR's ball catcher; CushionCatch).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from drake_catch.contracts import Detection, Sensor, Track
from drake_catch.frames import GRAVITY_P_M_S2, INTERCEPTION_PLANE_Z_M
from drake_catch.prediction.ballistic import robust_ballistic_fit
from drake_catch.prediction.track_predictor import TrackPredictor
from drake_catch.scenario import EkfConfig, PredictorConfig
from drake_catch.world.aerodynamics import propagate_to_plane

# Used when a detection carries no covariance: 5 cm per axis [m].
DEFAULT_POSITION_STD_M = 0.05
_MAX_STEP_S = 0.01
# RK4 step of the predicted flight to the plane: over a 1.5 s drag flight, 20 ms steps
# land within 1e-9 m of 5 ms steps (far below the 1e-4 finite-difference step of the
# intercept's sigma), at a quarter of the cost [s].
_CROSSING_STEP_S = 0.02
# Detections this close to the interception plane, or behind it, are not used [m].
_BEHIND_PLANE_MARGIN_M = 0.2


@dataclass(frozen=True)
class FilterResult:
    time_s: float
    x: np.ndarray  # [p, v, k]
    P: np.ndarray
    used: int
    rejected: int


def _flow(x: np.ndarray) -> np.ndarray:
    v, k = x[3:6], x[6]
    return np.concatenate([v, GRAVITY_P_M_S2 - k * np.linalg.norm(v) * v, [0.0]])


def _jacobian(x: np.ndarray) -> np.ndarray:
    v, k = x[3:6], x[6]
    speed = max(float(np.linalg.norm(v)), 1e-9)
    F = np.zeros((7, 7))
    F[0:3, 3:6] = np.eye(3)
    F[3:6, 3:6] = -k * (speed * np.eye(3) + np.outer(v, v) / speed)
    F[3:6, 6] = -speed * v
    return F


class DragEkf:
    """The filter itself, free of Drake, so it can be tested and reused."""

    def __init__(self, config: EkfConfig, nominal_drag_per_m: float):
        self._config = config
        self._k0 = nominal_drag_per_m

    def _predict(self, x, P, dt):
        steps = max(1, math.ceil(dt / _MAX_STEP_S))
        h = dt / steps
        q = self._config.process_acceleration_psd ** 2
        for _ in range(steps):
            F = _jacobian(x)
            Phi = np.eye(7) + F * h + F @ F * (h * h / 2)
            k1 = _flow(x)
            k2 = _flow(x + 0.5 * h * k1)
            k3 = _flow(x + 0.5 * h * k2)
            k4 = _flow(x + h * k3)
            x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            Q = np.zeros((7, 7))
            Q[0:3, 0:3] = q * h**3 / 3 * np.eye(3)
            Q[0:3, 3:6] = Q[3:6, 0:3] = q * h**2 / 2 * np.eye(3)
            Q[3:6, 3:6] = q * h * np.eye(3)
            Q[6, 6] = self._config.drag_random_walk ** 2 * h
            P = Phi @ P @ Phi.T + Q
        return x, P

    def _covariance(self, d: Detection) -> np.ndarray:
        if d.covariance_m2 is not None:
            covariance = np.asarray(d.covariance_m2, dtype=float).reshape(3, 3)
        else:
            covariance = DEFAULT_POSITION_STD_M ** 2 * np.eye(3)
        if d.sensor == Sensor.RADAR:
            covariance = covariance * self._config.radar_covariance_scale
        return covariance

    def _fit_variances(self, track: Track, inliers: np.ndarray, t0: float) -> np.ndarray:
        """Least-squares variances of the start's position and velocity, per axis.

        Cov = (A^T A)^-1 sigma^2 for the fit p(t) = p0 + v0 (t - t0), with sigma^2 the mean
        variance of the inliers on each axis, floored by initial_velocity_std_m_s.
        """
        chosen = [d for d, keep in zip(track.detections, inliers) if keep]
        t = np.array([d.capture_time_s - t0 for d in chosen])
        A = np.column_stack([np.ones_like(t), t])
        inverse = np.linalg.pinv(A.T @ A)
        variance = np.mean([np.diag(self._covariance(d)) for d in chosen], axis=0)
        # Floors for what the drag-free start cannot know: 10 cm, and the configured speed.
        position = inverse[0, 0] * variance + 0.1**2
        velocity = inverse[1, 1] * variance + self._config.initial_velocity_std_m_s ** 2
        return np.concatenate([position, velocity])

    def run(self, track: Track, init_points: int = 4) -> FilterResult | None:
        """Filters the whole track; None if it is too short to start."""
        detections = track.detections
        if len(detections) < max(3, init_points):
            return None
        # Start from a robust drag-free fit of the track so far, at its first inlier,
        # so that early ghosts and clutter cannot steer the start.
        robust = robust_ballistic_fit(track)
        if robust is None:
            return None
        (p0, v0, t0), inliers = robust
        first = int(np.argmax(inliers))
        t_first = detections[first].capture_time_s - t0
        p0 = p0 + v0 * t_first + 0.5 * GRAVITY_P_M_S2 * t_first**2
        v0 = v0 + GRAVITY_P_M_S2 * t_first
        t0 = detections[first].capture_time_s
        detections = detections[first:]
        x = np.concatenate([p0, v0, [self._k0]])
        P = np.diag([*self._fit_variances(track, inliers, t0),
                     (self._config.drag_prior_relative_std * self._k0) ** 2])
        t, used, rejected = t0, 0, 0
        H = np.hstack([np.eye(3), np.zeros((3, 4))])
        for d in detections:
            if d.position_m[2] < INTERCEPTION_PLANE_Z_M + _BEHIND_PLANE_MARGIN_M:
                rejected += 1  # at or behind the robot: not the incoming flight
                continue
            if d.capture_time_s > t:
                x_next, P_next = self._predict(x, P, d.capture_time_s - t)
                if x_next[2] < INTERCEPTION_PLANE_Z_M:
                    break  # the filtered flight has reached the plane: it is over
                x, P, t = x_next, P_next, d.capture_time_s
            innovation = np.asarray(d.position_m) - x[:3]
            R = self._covariance(d)
            S = P[:3, :3] + R
            if (used >= self._config.gate_after_updates
                    and innovation @ np.linalg.solve(S, innovation) > self._config.gate_chi2):
                rejected += 1
                continue
            K = P @ H.T @ np.linalg.inv(S)
            x = x + K @ innovation
            I_KH = np.eye(7) - K @ H
            P = I_KH @ P @ I_KH.T + K @ R @ K.T  # Joseph form
            x[6] = max(x[6], 0.0)  # drag cannot push forward
            used += 1
        return FilterResult(t, x, P, used, rejected)

    def intercept(self, track: Track, init_points: int = 4):
        """((X, Y), arrival time) from the filtered state, or None."""
        result = self.run(track, init_points)
        if result is None or result.x[5] >= 0:
            return None
        crossing = self._crossing(result.x)
        if crossing is None:
            return None
        if self.intercept_std_m(result, crossing) > self._config.publish_intercept_std_m:
            return None  # not converged yet: an estimate now would send the arm astray
        return ((float(crossing.position_m[0]), float(crossing.position_m[1])),
                result.time_s + crossing.time_to_cross_s)

    @staticmethod
    def _crossing(x: np.ndarray):
        return propagate_to_plane(x[:3], x[3:6], float(max(x[6], 0.0)), INTERCEPTION_PLANE_Z_M,
                                  step_s=_CROSSING_STEP_S)

    def intercept_std_m(self, result: FilterResult, base=None) -> float:
        """1-sigma of the predicted (X, Y) on the plane, worst axis.

        J P J^T, with J the Jacobian of the crossing point by finite differences;
        `base` is the crossing of result.x, when the caller has it already.
        """
        base = base if base is not None else self._crossing(result.x)
        J = np.zeros((2, 7))
        for i in range(7):
            step = 1e-4 if i < 6 else 1e-5
            x = result.x.copy()
            x[i] += step
            moved = self._crossing(x)
            if moved is None or base is None:
                return np.inf
            J[:, i] = (moved.position_m[:2] - base.position_m[:2]) / step
        return float(np.sqrt(np.max(np.diag(J @ result.P @ J.T))))


def make_ekf_predictor(config: PredictorConfig, nominal_drag_per_m: float) -> TrackPredictor:
    """The drag-aware EKF on the predictor port."""
    ekf = DragEkf(config.ekf, nominal_drag_per_m)
    return TrackPredictor("ekf", config,
                          lambda track: ekf.intercept(track, config.min_points))
