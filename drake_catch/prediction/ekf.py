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

from drake_catch.contracts import Detection, Track
from drake_catch.frames import GRAVITY_P_M_S2, INTERCEPTION_PLANE_Z_M
from drake_catch.prediction.ballistic import fit_ballistic
from drake_catch.prediction.track_predictor import TrackPredictor
from drake_catch.scenario import EkfConfig, PredictorConfig
from drake_catch.world.aerodynamics import propagate_to_plane

# Used when a detection carries no covariance: 5 cm per axis [m].
DEFAULT_POSITION_STD_M = 0.05
_MAX_STEP_S = 0.01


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

    @staticmethod
    def _covariance(d: Detection) -> np.ndarray:
        if d.covariance_m2 is not None:
            return np.asarray(d.covariance_m2, dtype=float).reshape(3, 3)
        return DEFAULT_POSITION_STD_M ** 2 * np.eye(3)

    def run(self, track: Track, init_points: int = 4) -> FilterResult | None:
        """Filters the whole track; None if it is too short to start."""
        detections = track.detections
        if len(detections) < max(2, init_points):
            return None
        fit = fit_ballistic(Track(detections[:init_points]))
        if fit is None:
            return None
        p0, v0, t0 = fit
        x = np.concatenate([p0, v0, [self._k0]])
        P = np.diag([*np.diag(self._covariance(detections[0])),
                     *[self._config.initial_velocity_std_m_s ** 2] * 3,
                     (self._config.drag_prior_relative_std * self._k0) ** 2])
        t, used, rejected = t0, 0, 0
        H = np.hstack([np.eye(3), np.zeros((3, 4))])
        for d in detections:
            if d.capture_time_s > t:
                x, P = self._predict(x, P, d.capture_time_s - t)
                t = d.capture_time_s
            innovation = np.asarray(d.position_m) - x[:3]
            S = P[:3, :3] + self._covariance(d)
            if innovation @ np.linalg.solve(S, innovation) > self._config.gate_chi2 and used >= 3:
                rejected += 1
                continue
            K = P @ H.T @ np.linalg.inv(S)
            x = x + K @ innovation
            I_KH = np.eye(7) - K @ H
            P = I_KH @ P @ I_KH.T + K @ self._covariance(d) @ K.T  # Joseph form
            x[6] = max(x[6], 0.0)  # drag cannot push forward
            used += 1
        return FilterResult(t, x, P, used, rejected)

    def intercept(self, track: Track, init_points: int = 4):
        """((X, Y), arrival time) from the filtered state, or None."""
        result = self.run(track, init_points)
        if result is None or result.x[5] >= 0:
            return None
        crossing = propagate_to_plane(result.x[:3], result.x[3:6], float(result.x[6]),
                                      INTERCEPTION_PLANE_Z_M)
        if crossing is None:
            return None
        return ((float(crossing.position_m[0]), float(crossing.position_m[1])),
                result.time_s + crossing.time_to_cross_s)


def make_ekf_predictor(config: PredictorConfig, nominal_drag_per_m: float) -> TrackPredictor:
    """The drag-aware EKF on the predictor port."""
    ekf = DragEkf(config.ekf, nominal_drag_per_m)
    return TrackPredictor("ekf", config,
                          lambda track: ekf.intercept(track, config.min_points))
