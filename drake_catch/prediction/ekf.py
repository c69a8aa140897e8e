"""EkfPredictor: a drag-aware extended Kalman filter over both sensors (ours).

State x = [p (3), v (3), k] in the paper frame, with dynamics p' = v,
v' = g - k |v| v (quadratic drag, k = rho Cd A / 2m), k' = white noise. Each detection
is fused with its own covariance (from the localiser's sensor model, or a default) and
gated by its Mahalanobis distance. The intercept comes from integrating the drag
dynamics forward from the filtered state, with its 1-sigma from the state covariance.
A radar detection's Doppler reading is fused too (line-of-sight speed, de-aliased
against the prediction). A filter that loses the flight (a run of rejections, or a
flight that stops coming in) restarts from the recent detections. The filter is
recursive: each new detection is one predict-and-update step from the state after the
previous one, and a detection that arrives late takes it back to the state before its
capture time, so it is used where it belongs. This is how the best catching systems
predict (DLR's ball catcher; CushionCatch). When to publish is the PublishPolicy's
decision.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from drake_catch.contracts import CAMERA_SENSORS, Detection, Sensor, Track
from drake_catch.frames import GRAVITY_P_M_S2, INTERCEPTION_PLANE_Z_M
from drake_catch.prediction.ballistic import drag_free_state_after, robust_ballistic_fit
from drake_catch.prediction.publish_policy import PublishPolicy
from drake_catch.prediction.track_predictor import (
    Prediction,
    RecursiveEstimator,
    TrackPredictor,
)
from drake_catch.scenario import EkfConfig, PredictorConfig
from drake_catch.world.aerodynamics import propagate_to_plane
from drake_catch.world.mounting import surface_to_centre

# Used when a detection carries no covariance: 5 cm per axis [m].
DEFAULT_POSITION_STD_M = 0.05
_MAX_STEP_S = 0.01
# RK4 step of the predicted flight to the plane: over a 1.5 s drag flight, 20 ms steps
# land within 1e-9 m of 5 ms steps (far below the 1e-4 finite-difference step of the
# intercept's sigma), at a quarter of the cost [s].
_CROSSING_STEP_S = 0.02
# Detections this close to the interception plane, or behind it, are not used [m].
_BEHIND_PLANE_MARGIN_M = 0.2
# Detections kept while the start waits for enough camera ones (the oldest are
# dropped); a start from both sensors once this many wait: about 0.5 s of radar frames.
_MAX_WAITING = 16


_POSITION_H = np.hstack([np.eye(3), np.zeros((3, 4))])


@dataclass(frozen=True)
class FilterResult:
    time_s: float
    x: np.ndarray  # [p, v, k]
    P: np.ndarray
    used: int
    rejected: int
    restarts: int = 0
    log_likelihood: float = 0.0  # as FilterState.log_likelihood


@dataclass(frozen=True)
class FilterState:
    """The filter after the detections so far, in capture-time order.

    Never mutated, so Drake's state copies share it, and a step back in time is a state
    kept earlier.
    """

    x: np.ndarray | None = None  # [p, v, k]; None before the start
    P: np.ndarray | None = None
    # The state's error against the camera's calibration bias (7 x 6), when the filter
    # considers one (EkfConfig.camera_bias_*); None when it does not.
    C: np.ndarray | None = None
    time_s: float = -math.inf
    used: int = 0
    rejected: int = 0
    restarts: int = 0
    camera_used: int = 0
    radar_wait: int = 0  # camera updates before the radar may join
    over: bool = False  # the filtered flight has reached the plane
    late_restart: bool = True  # whether a flight that stops coming in may restart
    # Sum of log N(innovation; 0, S) over the accepted position updates: how well the
    # flight model explains the detections (flight_identification maximises it).
    log_likelihood: float = 0.0
    rejected_run: tuple[Detection, ...] = ()  # the gate's rejections in a row
    waiting: tuple[Detection, ...] = ()  # before the start: the detections to start from
    recent: tuple[Detection, ...] = ()  # the last restart_window finite detections

    def __deepcopy__(self, memo) -> FilterState:
        return self

    def result(self) -> FilterResult | None:
        if self.x is None:
            return None
        return FilterResult(self.time_s, self.x, self.P, self.used, self.rejected,
                            self.restarts, self.log_likelihood)


@dataclass(frozen=True)
class FilterHistory:
    """The detections filtered so far, in capture-time order, and the state after each."""

    detections: tuple[Detection, ...] = ()
    states: tuple[FilterState, ...] = ()

    def __deepcopy__(self, memo) -> FilterHistory:
        return self

    def latest(self) -> FilterState:
        return self.states[-1] if self.states else FilterState()


def prior_drag_per_m(config: EkfConfig, nominal_drag_per_m: float) -> float:
    """The k the filter's prior is centred on.

    An identified `config.drag_per_m` (flight_identification), else the object's nominal.
    """
    return config.drag_per_m if config.drag_per_m is not None else nominal_drag_per_m


def capture_order(d: Detection) -> float:
    """Sort key: capture time, with non-finite times last (they are rejected)."""
    return d.capture_time_s if math.isfinite(d.capture_time_s) else math.inf


def _joseph_update(x: np.ndarray, P: np.ndarray, H: np.ndarray, innovation: np.ndarray,
                   R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The Kalman update in Joseph form, which keeps P symmetric positive definite."""
    S = H @ P @ H.T + R
    K = P @ H.T @ np.linalg.inv(S)
    I_KH = np.eye(len(x)) - K @ H
    return x + K @ innovation, I_KH @ P @ I_KH.T + K @ R @ K.T


def camera_bias_jacobian(point_m: np.ndarray, camera_m: np.ndarray) -> np.ndarray:
    """How a camera point moves with its pose's error b = [rotation (3), translation (3)].

    A believed pose rotated by a small d_theta about the camera and shifted by d_t puts
    a point r from the camera at d_theta x r + d_t: [-[r]x, I] (3 x 6).
    """
    r = np.asarray(point_m, dtype=float) - np.asarray(camera_m, dtype=float)
    skew = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
    return np.hstack([-skew, np.eye(3)])


def consider_innovation_covariance(P, C, Pbb, H, Hb, R) -> np.ndarray:
    """S of a measurement z = H x + Hb b + v with b a consider parameter."""
    cross = H @ C @ Hb.T
    return H @ P @ H.T + cross + cross.T + Hb @ Pbb @ Hb.T + R


def consider_update(x, P, C, Pbb, H, Hb, innovation, R):
    """The Schmidt-Kalman update: x and its covariances updated, the bias b left alone.

    K = (P H^T + C Hb^T) S^-1; P - K S K^T and C - K (H C + Hb Pbb) are the state's
    covariance and its cross-covariance with b after the update (Schmidt 1966; Simon,
    "Optimal State Estimation", 2006, section 7.5).
    """
    S = consider_innovation_covariance(P, C, Pbb, H, Hb, R)
    K = (P @ H.T + C @ Hb.T) @ np.linalg.inv(S)
    P = P - K @ S @ K.T
    return x + K @ innovation, 0.5 * (P + P.T), C - K @ (H @ C + Hb @ Pbb)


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
        """The filter with `nominal_drag_per_m`, the object's k from its aerodynamics."""
        self._config = config
        self._k0 = prior_drag_per_m(config, nominal_drag_per_m)
        rotation = math.radians(config.camera_bias_rotation_std_deg)
        translation = config.camera_bias_translation_std_m
        # The camera's calibration bias, a consider parameter; None when not considered.
        self._Pbb = (np.diag([rotation ** 2] * 3 + [translation ** 2] * 3)
                     if rotation > 0 or translation > 0 else None)

    def _predict(self, x, P, dt, C=None):
        """The state, its covariance and its cross-covariance with the bias, dt later."""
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
            if C is not None:
                C = Phi @ C
        return x, P, C

    def _position_measurement(self, d: Detection) -> np.ndarray:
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
        elif d.sensor in CAMERA_SENSORS and self._config.camera_centre_spread_m > 0:
            covariance = covariance + self._config.camera_centre_spread_m ** 2 * np.eye(3)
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
        """The start, and how many camera updates the radar waits for; (None, 0) to wait.

        Near the release the radar cannot resolve Piglet from the thrower's hand (its
        angular resolution is metres at that range; docs/sources.md) and its positions are
        ten times coarser than the camera's: with `init_points` camera detections the
        flight starts from them alone, and radar detections join once
        `radar_after_camera_updates` camera detections have been fused, so the gate, not
        the start, judges them. Detections wait for that until `_MAX_WAITING` of them have
        come (the camera does not see the flight); then, or with the wait set to 0, the
        start is from both sensors.
        """
        need = max(3, init_points)
        wait = self._config.radar_after_camera_updates
        if wait > 0:
            camera = tuple(d for d in detections if d.sensor in CAMERA_SENSORS)
            if len(camera) >= need:
                start = self._start(camera)
                if start is not None:
                    x, P, C, t0, first = start
                    index = next(i for i, d in enumerate(detections) if d is camera[first])
                    return (x, P, C, t0, index), wait
            if len(detections) < _MAX_WAITING:
                return None, 0
        if len(detections) < need:
            return None, 0
        return self._start(detections), 0

    def _start(self, detections: tuple[Detection, ...]):
        """(x, P, C, t, index of the first detection to filter) from a robust drag-free fit.

        The fit starts at its first inlier, so early ghosts and clutter cannot steer it.
        With the camera's bias considered, the start's position carries the bias of its
        points: their mean bias Jacobian (radar points none) times the bias's prior.
        """
        robust = robust_ballistic_fit(Track(detections))
        if robust is None:
            return None
        (p0, v0, t0), inliers = robust
        first = int(np.argmax(inliers))
        p0, v0 = drag_free_state_after(p0, v0, detections[first].capture_time_s - t0)
        t0 = detections[first].capture_time_s
        x = np.concatenate([p0, v0, [self._k0]])
        P = np.diag([*self._fit_variances(Track(detections), inliers, t0),
                     (self._config.drag_prior_relative_std * self._k0) ** 2])
        C = None
        if self._Pbb is not None:
            chosen = [d for d, keep in zip(detections, inliers) if keep]
            Hb = np.mean([self._bias_jacobian(d) for d in chosen], axis=0)
            C = np.zeros((7, 6))
            C[:3] = Hb @ self._Pbb
            P[:3, :3] += Hb @ self._Pbb @ Hb.T
        return x, P, C, t0, first

    def _bias_jacobian(self, d: Detection) -> np.ndarray:
        """How the detection moves with the camera's bias: 0 for the radar (3 x 6)."""
        if d.sensor not in CAMERA_SENSORS or d.sensor_position_m is None:
            return np.zeros((3, 6))
        return camera_bias_jacobian(d.position_m, d.sensor_position_m)

    def run(self, track: Track, init_points: int = 4) -> FilterResult | None:
        """The filter over a whole track, in capture-time order; None if it never started.

        The same recursion as the closed loop's: detections sorted by capture time (stable
        for ties), then one `step` each. A non-finite detection says nothing: rejected.
        """
        state = FilterState()
        for d in sorted(track.detections, key=capture_order):
            state = self.step(state, d, init_points)
        return state.result()

    def step(self, state: FilterState, d: Detection, init_points: int = 4) -> FilterState:
        """The filter after one more detection, the newest by capture time: O(1).

        Before the start it collects detections until a robust drag-free fit of them
        can start the flight. Then each detection is predicted to and fused. A run of
        `restart_after_rejections` rejected detections has lost the flight: the filter
        restarts from them. One whose flight no longer comes toward the robot restarts
        once from the last `restart_window` detections.
        """
        if not (math.isfinite(d.capture_time_s) and np.all(np.isfinite(d.position_m))):
            return replace(state, rejected=state.rejected + 1)
        state = replace(state, recent=(*state.recent, d)[-self._config.restart_window:])
        if state.x is None:
            waiting = (*state.waiting, d)[-_MAX_WAITING:]
            return self._try_start(replace(state, waiting=waiting), init_points)
        if state.over:
            return state  # the filtered flight has reached the plane: it is over
        state = self._fuse(state, d)
        if (state.late_restart and state.x[5] >= 0 and state.restarts == 0
                and len(state.recent) >= self._config.restart_window):
            # The filtered flight no longer comes toward the robot: start again late.
            again = FilterState(late_restart=False)
            for recent in state.recent:
                again = self.step(again, recent, init_points)
            if again.x is not None:
                state = replace(again, used=state.used + again.used,
                                rejected=state.rejected + again.rejected,
                                restarts=again.restarts + 1,
                                log_likelihood=state.log_likelihood + again.log_likelihood)
        return state

    def _try_start(self, state: FilterState, init_points: int) -> FilterState:
        """Started from the waiting detections if they allow it, else still waiting.

        From the camera alone once it has max(3, init_points) detections (the radar joins
        after `radar_after_camera_updates` camera updates); from both sensors only when
        `_MAX_WAITING` detections have come without enough camera ones.
        """
        detections = state.waiting
        start, radar_wait = self._camera_first_start(detections, init_points)
        if start is None:
            return state
        x, P, C, t, first = start
        state = replace(state, x=x, P=P, C=C, time_s=t, waiting=(), radar_wait=radar_wait)
        for d in detections[first:]:
            state = self._fuse(state, d)
        return state

    def _fuse(self, state: FilterState, d: Detection) -> FilterState:
        """The started filter after predicting to one detection and fusing it."""
        if d.position_m[2] < INTERCEPTION_PLANE_Z_M + _BEHIND_PLANE_MARGIN_M:
            return replace(state, rejected=state.rejected + 1)  # at or behind the robot
        if d.sensor == Sensor.RADAR and state.camera_used < state.radar_wait:
            return state  # the flight is not yet known well enough to gate the radar
        if state.over:
            return state
        x, P, C, t = state.x, state.P, state.C, state.time_s
        if d.capture_time_s > t:
            x_next, P_next, C_next = self._predict(x, P, d.capture_time_s - t, C)
            if x_next[2] < INTERCEPTION_PLANE_Z_M:
                return replace(state, over=True)  # the filtered flight reached the plane
            x, P, C, t = x_next, P_next, C_next, d.capture_time_s
        accepted, x, P, C, log_likelihood = self._update(
            x, P, d, gate=state.used >= self._config.gate_after_updates, C=C)
        if accepted:
            return replace(state, x=x, P=P, C=C, time_s=t, used=state.used + 1,
                           rejected_run=(),
                           camera_used=state.camera_used + (d.sensor in CAMERA_SENSORS),
                           log_likelihood=state.log_likelihood + log_likelihood)
        run = (*state.rejected_run, d)
        state = replace(state, x=x, P=P, C=C, time_s=t, rejected=state.rejected + 1,
                        rejected_run=run)
        if len(run) < self._config.restart_after_rejections:
            return state
        restart = self._start(run)
        if restart is None:
            return state
        x, P, C, t, first = restart
        state = replace(state, x=x, P=P, C=C, time_s=t, rejected_run=(),
                        restarts=state.restarts + 1)
        for again in run[first:]:
            state = self._fuse(state, again)
        return state

    def _update(self, x: np.ndarray, P: np.ndarray, d: Detection, gate: bool = True,
                C: np.ndarray | None = None):
        """(accepted, x, P, C, log-likelihood) after fusing one detection.

        Its position, then its Doppler; the log-likelihood is the position innovation's.
        With the camera's bias considered (C given), a camera point's innovation holds
        the bias too, and the update is the Schmidt-Kalman one.
        """
        innovation = self._position_measurement(d) - x[:3]
        R = self._covariance(d)
        Hb = None if C is None else self._bias_jacobian(d)
        S = (P[:3, :3] + R if C is None else consider_innovation_covariance(
            P, C, self._Pbb, _POSITION_H, Hb, R))
        mahalanobis2 = float(innovation @ np.linalg.solve(S, innovation))
        if gate and mahalanobis2 > self._config.gate_chi2:
            return False, x, P, C, 0.0
        log_likelihood = -0.5 * (mahalanobis2 + np.linalg.slogdet(2 * np.pi * S)[1])
        if C is None:
            x, P = _joseph_update(x, P, _POSITION_H, innovation, R)
        else:
            x, P, C = consider_update(x, P, C, self._Pbb, _POSITION_H, Hb, innovation, R)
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
                if C is None:
                    x, P = _joseph_update(x, P, H, innovation_v, R_v)
                else:  # the radar's Doppler holds none of the camera's bias
                    x, P, C = consider_update(x, P, C, self._Pbb, H, np.zeros((1, 6)),
                                              innovation_v, R_v)
        x[6] = max(x[6], 0.0)  # drag cannot push forward
        return True, x, P, C, float(log_likelihood)

    def follow(self, track: Track, history: FilterHistory,
               init_points: int = 4) -> FilterHistory:
        """The history after the track's detections, kept in capture-time order.

        Detections the history has already filtered, in the same order, are not filtered
        again: each new detection is one `step`. A detection that arrives late (captured
        before ones already filtered) takes the filter back to the state before it, and
        the later ones are filtered again after it, so the estimate is the one of the
        sorted track. A new track (the first detections differ) starts from scratch.
        """
        kept = 0
        for old, new in zip(history.detections, track.detections):
            if old is not new and old != new:
                break
            kept += 1
        if kept == len(track.detections) == len(history.detections):
            return history
        states = list(history.states[:kept])
        state = states[-1] if states else FilterState()
        for d in track.detections[kept:]:
            state = self.step(state, d, init_points)
            states.append(state)
        return FilterHistory(track.detections, tuple(states))

    def intercept(self, track: Track, init_points: int = 4) -> Prediction | None:
        """The predicted crossing with its 1-sigma, from the filtered state; or None."""
        return self.prediction(self.run(track, init_points))

    def prediction(self, result: FilterResult | None) -> Prediction | None:
        """The crossing of a filtered state, with its 1-sigma; None if it never crosses."""
        if result is None or result.x[5] >= 0:
            return None
        crossing = self._crossing(result.x)
        if crossing is None:
            return None
        point, covariance = with_crossing_prior(crossing.position_m[:2],
                                                self.intercept_covariance(result, crossing),
                                                self._config)
        return Prediction((float(point[0]), float(point[1])),
                          result.time_s + crossing.time_to_cross_s,
                          worst_axis_std_m(covariance),
                          tuple(float(v) for v in crossing.velocity_m_s))

    @staticmethod
    def _crossing(x: np.ndarray):
        return propagate_to_plane(x[:3], x[3:6], float(max(x[6], 0.0)), INTERCEPTION_PLANE_Z_M,
                                  step_s=_CROSSING_STEP_S)

    def intercept_std_m(self, result: FilterResult, base=None) -> float:
        """1-sigma of the predicted (X, Y) on the plane, worst axis.

        `base` is the crossing of result.x, when the caller has it already.
        """
        return worst_axis_std_m(self.intercept_covariance(result, base))

    def intercept_covariance(self, result: FilterResult, base=None) -> np.ndarray:
        """Covariance of the predicted (X, Y) on the plane [m^2]; infinite if it never crosses.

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
                return np.full((2, 2), np.inf)
            J[:, i] = (moved.position_m[:2] - base.position_m[:2]) / step
        return J @ result.P @ J.T


def worst_axis_std_m(covariance_m2: np.ndarray) -> float:
    """The larger 1-sigma of a crossing's two axes [m], the one the publish policy reads."""
    return float(np.sqrt(np.max(np.diag(covariance_m2))))


def with_crossing_prior(point_xy_m: np.ndarray, covariance_m2: np.ndarray,
                        config: EkfConfig) -> tuple[np.ndarray, np.ndarray]:
    """The predicted crossing combined with the lab's prior over crossings, if it has one.

    The product of N(point, covariance) and N(prior mean, diag(prior std^2)), in the
    information form; a crossing whose covariance is not finite is left as it is.
    """
    point = np.asarray(point_xy_m, dtype=float)
    if config.crossing_prior_mean_xy_m is None or not np.all(np.isfinite(covariance_m2)):
        return point, covariance_m2
    prior_information = np.diag(1.0 / np.square(config.crossing_prior_std_xy_m))
    information = np.linalg.inv(covariance_m2)
    combined = np.linalg.inv(prior_information + information)
    mean = combined @ (prior_information @ np.asarray(config.crossing_prior_mean_xy_m)
                       + information @ point)
    return mean, combined


def make_ekf_predictor(config: PredictorConfig, nominal_drag_per_m: float,
                       policy: PublishPolicy) -> TrackPredictor:
    """The drag-aware EKF on the predictor port, recursive, publishing by `policy`."""
    ekf = DragEkf(config.ekf, nominal_drag_per_m)

    def update(track: Track, history: FilterHistory):
        history = ekf.follow(track, history, config.min_points)
        return ekf.prediction(history.latest().result()), history

    return TrackPredictor("ekf", config, RecursiveEstimator(FilterHistory(), update), policy)


def build_ekf_predictor(context) -> TrackPredictor:
    """The registry's factory (drake_catch.registry): publishing by the scenario's policy."""
    scenario = context.scenario
    policy = PublishPolicy(scenario.predictor.ekf, context.travel_time_s,
                           tuple(scenario.robot.home_xy_m),
                           scenario.predictor.latency.bounds_s()[1])
    return make_ekf_predictor(scenario.predictor, context.nominal_drag_per_m, policy)


def offline_ekf(drag_per_m: float, min_points: int):
    """The registry's offline estimator: the default filter with this drag, on a track."""
    ekf = DragEkf(EkfConfig(), drag_per_m)
    return lambda track: ekf.intercept(track, min_points)
