"""EkfPredictor: a drag-aware extended Kalman filter over both sensors (ours).

State x = [p (3), v (3), k] in the paper frame, with dynamics p' = v,
v' = g - k |v| v (quadratic drag, k = rho Cd A / 2m), k' = white noise. Each detection
is fused with its own covariance (from the localiser's sensor model, or a default) and
gated by its Mahalanobis distance. The intercept comes from integrating the drag
dynamics forward from the filtered state, with its 1-sigma from the state covariance.
A radar detection's Doppler reading is fused too (line-of-sight speed, de-aliased
against the prediction). A filter that loses the flight (a run of rejections, or a
flight that stops coming in) restarts from the recent detections. The filter reruns
over the whole track on each update, in capture-time order, so late-arriving detections
are used where they belong. This is how the best catching systems predict (DLR's ball
catcher; CushionCatch). When to publish is the PublishPolicy's decision.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from drake_catch.contracts import CAMERA_SENSORS, Detection, Sensor, Track
from drake_catch.frames import GRAVITY_P_M_S2, INTERCEPTION_PLANE_Z_M
from drake_catch.prediction.ballistic import robust_ballistic_fit
from drake_catch.prediction.publish_policy import PublishPolicy
from drake_catch.prediction.track_predictor import Prediction, TrackPredictor
from drake_catch.scenario import EkfConfig, PredictorConfig
from drake_catch.sensors.mounting import surface_to_centre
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


_POSITION_H = np.hstack([np.eye(3), np.zeros((3, 4))])


@dataclass(frozen=True)
class FilterResult:
    time_s: float
    x: np.ndarray  # [p, v, k]
    P: np.ndarray
    used: int
    rejected: int
    restarts: int = 0


def _joseph_update(x: np.ndarray, P: np.ndarray, H: np.ndarray, innovation: np.ndarray,
                   R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The Kalman update in Joseph form, which keeps P symmetric positive definite."""
    S = H @ P @ H.T + R
    K = P @ H.T @ np.linalg.inv(S)
    I_KH = np.eye(len(x)) - K @ H
    return x + K @ innovation, I_KH @ P @ I_KH.T + K @ R @ K.T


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

    def _position_measurement(self, d: Detection, x: np.ndarray) -> np.ndarray:
        """The detection, moved from the visible surface to the toy's centre.

        A camera sees the surface that faces it: the median of its pixels lies in front
        of the centre by about `camera_surface_offset_m` along the line of sight.
        """
        offset = self._config.camera_surface_offset_m
        if d.sensor not in CAMERA_SENSORS or d.sensor_position_m is None or offset == 0:
            return np.asarray(d.position_m, dtype=float)
        return surface_to_centre(d.position_m, d.sensor_position_m, offset)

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

    def _camera_first_start(self, detections: tuple[Detection, ...], init_points: int):
        """The start, and how many camera updates the radar waits for.

        Near the release the radar cannot resolve Piglet from the thrower's hand (its
        angular resolution is metres at that range; docs/sources.md) and its positions are ten
        times coarser than the camera's: with `init_points` camera detections the flight
        starts from them alone, and radar detections join once
        `radar_after_camera_updates` camera detections have been fused, so the gate,
        not the start, judges them. A track with fewer camera detections starts from all.
        """
        wait = self._config.radar_after_camera_updates
        if wait > 0:
            camera = tuple(d for d in detections if d.sensor in CAMERA_SENSORS)
            if len(camera) >= max(3, init_points):
                start = self._start(camera)
                if start is not None:
                    x, P, t0, first = start
                    index = next(i for i, d in enumerate(detections) if d is camera[first])
                    return (x, P, t0, index), wait
        return self._start(detections), 0

    def _start(self, detections: tuple[Detection, ...]):
        """(x, P, t, index of the first detection to filter) from a robust drag-free fit.

        The fit starts at its first inlier, so early ghosts and clutter cannot steer it.
        """
        robust = robust_ballistic_fit(Track(detections))
        if robust is None:
            return None
        (p0, v0, t0), inliers = robust
        first = int(np.argmax(inliers))
        t_first = detections[first].capture_time_s - t0
        p0 = p0 + v0 * t_first + 0.5 * GRAVITY_P_M_S2 * t_first**2
        v0 = v0 + GRAVITY_P_M_S2 * t_first
        t0 = detections[first].capture_time_s
        x = np.concatenate([p0, v0, [self._k0]])
        P = np.diag([*self._fit_variances(Track(detections), inliers, t0),
                     (self._config.drag_prior_relative_std * self._k0) ** 2])
        return x, P, t0, first

    def run(self, track: Track, init_points: int = 4,
            late_restart: bool = True) -> FilterResult | None:
        """Filters the whole track; None if it is too short to start.

        A filter that rejects `restart_after_rejections` detections in a row has lost
        the flight: it restarts from those detections. One whose flight no longer
        reaches the plane restarts from the last `restart_window` detections.
        """
        # In capture-time order, whatever order they arrived in (stable for ties). A
        # detection with a non-finite time or position says nothing: it is rejected.
        finite = [d for d in track.detections
                  if math.isfinite(d.capture_time_s) and np.all(np.isfinite(d.position_m))]
        detections = tuple(sorted(finite, key=lambda d: d.capture_time_s))
        if len(detections) < max(3, init_points):
            return None
        start, radar_wait = self._camera_first_start(detections, init_points)
        if start is None:
            return None
        x, P, t, i = start
        used = run = restarts = camera_used = 0
        rejected = len(track.detections) - len(detections)
        while i < len(detections):
            d = detections[i]
            i += 1
            if d.position_m[2] < INTERCEPTION_PLANE_Z_M + _BEHIND_PLANE_MARGIN_M:
                rejected += 1  # at or behind the robot: not the incoming flight
                continue
            if d.sensor == Sensor.RADAR and camera_used < radar_wait:
                continue  # the flight is not yet known well enough to gate the radar
            if d.capture_time_s > t:
                x_next, P_next = self._predict(x, P, d.capture_time_s - t)
                if x_next[2] < INTERCEPTION_PLANE_Z_M:
                    break  # the filtered flight has reached the plane: it is over
                x, P, t = x_next, P_next, d.capture_time_s
            accepted, x, P = self._update(x, P, d,
                                          gate=used >= self._config.gate_after_updates)
            if accepted:
                used, run = used + 1, 0
                camera_used += d.sensor in CAMERA_SENSORS
                continue
            rejected, run = rejected + 1, run + 1
            if run >= self._config.restart_after_rejections:
                window = detections[i - run:i]
                restart = self._start(window)
                if restart is not None:
                    x, P, t, first = restart
                    i, run, restarts = i - run + first, 0, restarts + 1
        if (late_restart and x[5] >= 0 and restarts == 0
                and len(detections) >= self._config.restart_window):
            # The filtered flight no longer comes toward the robot: start again late.
            recent = Track(detections[-self._config.restart_window:])
            result = self.run(recent, init_points, late_restart=False)
            if result is not None:
                return replace(result, used=used + result.used,
                               rejected=rejected + result.rejected, restarts=restarts + 1)
        return FilterResult(t, x, P, used, rejected, restarts)

    def _update(self, x: np.ndarray, P: np.ndarray, d: Detection, gate: bool = True):
        """(accepted, x, P) after fusing one detection's position, then its Doppler."""
        innovation = self._position_measurement(d, x) - x[:3]
        R = self._covariance(d)
        S = P[:3, :3] + R
        if gate and innovation @ np.linalg.solve(S, innovation) > self._config.gate_chi2:
            return False, x, P
        x, P = _joseph_update(x, P, _POSITION_H, innovation, R)
        doppler = d.radial_velocity
        if (doppler is not None and d.sensor_position_m is not None
                and self._config.use_radial_velocity):
            line = x[:3] - np.asarray(d.sensor_position_m)
            r = float(np.linalg.norm(line))
            u = line / r
            predicted = float(u @ x[3:6])
            measured = doppler.value_m_s
            if doppler.period_m_s > 0:  # the alias nearest the prediction
                measured += doppler.period_m_s * round((predicted - measured)
                                                      / doppler.period_m_s)
            H = np.zeros((1, 7))
            H[0, 0:3] = (x[3:6] - predicted * u) / r
            H[0, 3:6] = u
            R_v = np.array([[doppler.std_m_s ** 2]])
            innovation_v = np.array([measured - predicted])
            S_v = float((H @ P @ H.T + R_v)[0, 0])
            if innovation_v[0] ** 2 / S_v <= self._config.radial_velocity_gate_chi2:
                x, P = _joseph_update(x, P, H, innovation_v, R_v)
        x[6] = max(x[6], 0.0)  # drag cannot push forward
        return True, x, P

    def intercept(self, track: Track, init_points: int = 4) -> Prediction | None:
        """The predicted crossing with its 1-sigma, from the filtered state; or None."""
        result = self.run(track, init_points)
        if result is None or result.x[5] >= 0:
            return None
        crossing = self._crossing(result.x)
        if crossing is None:
            return None
        return Prediction((float(crossing.position_m[0]), float(crossing.position_m[1])),
                          result.time_s + crossing.time_to_cross_s,
                          self.intercept_std_m(result, crossing))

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


def make_ekf_predictor(config: PredictorConfig, nominal_drag_per_m: float,
                       policy: PublishPolicy) -> TrackPredictor:
    """The drag-aware EKF on the predictor port, publishing by `policy`."""
    ekf = DragEkf(config.ekf, nominal_drag_per_m)
    return TrackPredictor("ekf", config,
                          lambda track: ekf.intercept(track, config.min_points), policy)
