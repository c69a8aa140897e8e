"""Identify the thrown object's flight model from its tracks, as a lab measures its toy (ours).

The EKF needs the object's drag constant k = rho Cd A / (2 m) and how far a flight
strays from the drag law (its white-noise acceleration and the random walk of k). A plush
toy's Cd is not published (0.8-1.2 is plausible, docs/sources.md), so the filter's prior
is wide unless it is measured. Here it is measured from throws, through the sensors:

1. Drag: each throw's camera detections, moved from the surface to the toy's centre, are
   fitted by a drag flight (p0, v0, k), weighted by each detection's covariance and
   robust to blurred or border-cut frames; the throws are pooled with a random-effects
   model (DerSimonian and Laird 1986), which separates a real spread of k between throws
   from the fits' own noise. The pooled mean is the EKF's nominal k.
2. How much to trust it, and the process noise: the prior's 1-sigma on k, the white-noise
   acceleration and the drag random walk that maximise the likelihood of the EKF's own
   innovations over the same tracks (empirical Bayes, on a grid). The between-throw
   spread of step 1 is reported beside it, not used: correlated errors of one throw's
   camera frames (a tumbling toy's visible centre) inflate it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from drake_catch.contracts import Sensor, Track
from drake_catch.prediction.ballistic import drag_free_state_after, robust_ballistic_fit
from drake_catch.prediction.ekf import DragEkf, capture_order, prior_drag_per_m
from drake_catch.scenario import EkfConfig
from drake_catch.world.aerodynamics import propagate
from drake_catch.world.mounting import surface_to_centre

# Camera detections a throw needs for its own fit of k (7 unknowns, 3 numbers each).
MIN_FIT_DETECTIONS = 8
# The likelihood grid: white-noise acceleration [m/s^2/sqrt(Hz)], random walk of k
# [1/m/sqrt(s)], the prior's 1-sigma on k relative to its mean. The acceleration's reaches
# 10: the tumbling bottle's tracks chose 1, the top of a grid that ended there.
PROCESS_ACCELERATION_GRID = (0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0)
DRAG_RANDOM_WALK_GRID = (0.0, 0.003, 0.01)
DRAG_PRIOR_RELATIVE_STD_GRID = (0.02, 0.05, 0.1, 0.25)
# Residuals beyond this many sigma count linearly (soft L1): a few blurred frames.
_ROBUST_SCALE_SIGMA = 3.0


@dataclass(frozen=True)
class ThrowDragFit:
    """One throw's drag constant and its standard error [1/m]."""

    drag_per_m: float
    standard_error_per_m: float
    detections: int
    rms_residual_sigma: float  # whitened residual RMS: about 1 when covariances are right


@dataclass(frozen=True)
class PooledDrag:
    """The random-effects mean of k, its standard error and the spread between throws."""

    drag_per_m: float
    standard_error_per_m: float
    between_throws_std_per_m: float
    throws: int


@dataclass(frozen=True)
class FlightIdentification:
    """What the tracks say about the flight model, and the EKF settings that follow."""

    drag: PooledDrag
    drag_prior_relative_std: float
    process_acceleration_psd: float
    drag_random_walk: float
    # Log-likelihood of the EKF's innovations per (prior std, psd, random walk), summed
    # over the tracks.
    log_likelihood: dict[tuple[float, float, float], float]
    fits: tuple[ThrowDragFit, ...]

    def apply(self, config: EkfConfig) -> EkfConfig:
        """The EKF configuration with the identified flight model."""
        return replace(config, drag_per_m=self.drag.drag_per_m,
                       drag_prior_relative_std=self.drag_prior_relative_std,
                       process_acceleration_psd=self.process_acceleration_psd,
                       drag_random_walk=self.drag_random_walk)


def _centre_points(track: Track, surface_offset_m: float):
    """(detections, times, centre points, covariances) of the main camera's detections.

    In capture order; each point moved from the visible surface to the toy's centre.
    """
    camera = sorted((d for d in track.detections if d.sensor == Sensor.CAMERA
                     and d.covariance_m2 is not None and d.sensor_position_m is not None
                     and math.isfinite(d.capture_time_s) and np.all(np.isfinite(d.position_m))),
                    key=capture_order)
    times = np.array([d.capture_time_s for d in camera])
    points = np.array([surface_to_centre(d.position_m, d.sensor_position_m, surface_offset_m)
                       for d in camera]).reshape(-1, 3)
    covariances = np.array([np.reshape(d.covariance_m2, (3, 3)) for d in camera]).reshape(-1, 3, 3)
    return camera, times, points, covariances


def _flight_positions(x: np.ndarray, times: np.ndarray) -> np.ndarray:
    """Positions of the drag flight x = (p, v, k) at `times`, from the state at times[0]."""
    p, v, k = x[:3], x[3:6], float(x[6])
    positions = [p]
    for dt in np.diff(times):
        p, v = propagate(p, v, k, float(dt))
        positions.append(p)
    return np.array(positions)


def fit_throw_drag(track: Track, surface_offset_m: float,
                   initial_drag_per_m: float) -> ThrowDragFit | None:
    """One throw's k from its camera detections; None with too few of them.

    Whitened by each detection's covariance (Cholesky), soft-L1 robust; the standard
    error is the Gauss-Newton one, scaled by the fit's reduced chi-square (the
    localiser's covariance is only a model).
    """
    camera, times, points, covariances = _centre_points(track, surface_offset_m)
    if len(times) < MIN_FIT_DETECTIONS or np.ptp(times) <= 0:
        return None
    start = robust_ballistic_fit(Track(tuple(camera)))
    if start is None:
        return None
    (p0, v0, t0), _ = start
    x0 = np.concatenate([*drag_free_state_after(p0, v0, times[0] - t0), [initial_drag_per_m]])
    whiten = np.array([np.linalg.inv(np.linalg.cholesky(c)) for c in covariances])

    def residuals(x: np.ndarray) -> np.ndarray:
        error = _flight_positions(x, times) - points
        return np.einsum("nij,nj->ni", whiten, error).ravel()

    from scipy.optimize import least_squares  # 0.5 s to import: not on every CLI start

    lower = np.concatenate([np.full(6, -np.inf), [0.0]])
    solution = least_squares(residuals, x0, loss="soft_l1", f_scale=_ROBUST_SCALE_SIGMA,
                             bounds=(lower, np.full(7, np.inf)), x_scale="jac")
    r = residuals(solution.x)
    dof = max(r.size - 7, 1)
    reduced_chi2 = float(r @ r) / dof
    J = solution.jac
    try:
        covariance = np.linalg.inv(J.T @ J) * reduced_chi2
    except np.linalg.LinAlgError:
        return None
    standard_error = float(np.sqrt(max(covariance[6, 6], 0.0)))
    if not (math.isfinite(standard_error) and standard_error > 0):
        return None
    return ThrowDragFit(float(solution.x[6]), standard_error, len(times),
                        float(np.sqrt(reduced_chi2)))


def pool_random_effects(values, standard_errors) -> PooledDrag:
    """DerSimonian-Laird random-effects pooling of per-throw estimates."""
    values = np.asarray(values, dtype=float)
    variances = np.asarray(standard_errors, dtype=float) ** 2
    if len(values) == 0:
        raise ValueError("no throw to pool")
    w = 1.0 / variances
    fixed = float(np.sum(w * values) / np.sum(w))
    q = float(np.sum(w * (values - fixed) ** 2))
    denominator = float(np.sum(w) - np.sum(w * w) / np.sum(w))
    tau2 = max(0.0, (q - (len(values) - 1)) / denominator) if denominator > 0 else 0.0
    w_star = 1.0 / (variances + tau2)
    mean = float(np.sum(w_star * values) / np.sum(w_star))
    return PooledDrag(mean, float(1.0 / np.sqrt(np.sum(w_star))), float(np.sqrt(tau2)),
                      len(values))


def innovation_log_likelihood(tracks, config: EkfConfig, nominal_drag_per_m: float,
                              min_points: int = 4) -> float:
    """The EKF's log-likelihood of its accepted position innovations, over all tracks."""
    ekf = DragEkf(config, nominal_drag_per_m)
    results = (ekf.run(track, min_points) for track in tracks)
    return sum(result.log_likelihood for result in results if result is not None)


def identify_flight(tracks, config: EkfConfig, nominal_drag_per_m: float,
                    process_acceleration_grid=PROCESS_ACCELERATION_GRID,
                    drag_random_walk_grid=DRAG_RANDOM_WALK_GRID,
                    drag_prior_grid=DRAG_PRIOR_RELATIVE_STD_GRID) -> FlightIdentification:
    """The flight model the tracks support; ValueError if no track can be fitted."""
    start_k = prior_drag_per_m(config, nominal_drag_per_m)
    fits = tuple(fit for fit in (fit_throw_drag(track, config.camera_surface_offset_m, start_k)
                                 for track in tracks) if fit is not None)
    if not fits:
        raise ValueError(f"none of the {len(tracks)} tracks has {MIN_FIT_DETECTIONS} or more "
                         "camera detections to fit a flight to")
    drag = pool_random_effects([f.drag_per_m for f in fits],
                               [f.standard_error_per_m for f in fits])
    with_drag = replace(config, drag_per_m=drag.drag_per_m)
    likelihood = {
        (prior, q, walk): innovation_log_likelihood(
            tracks, replace(with_drag, drag_prior_relative_std=prior,
                            process_acceleration_psd=q, drag_random_walk=walk),
            nominal_drag_per_m)
        for prior in drag_prior_grid for q in process_acceleration_grid
        for walk in drag_random_walk_grid}
    best_prior, best_q, best_walk = max(likelihood, key=likelihood.get)
    return FlightIdentification(drag, best_prior, best_q, best_walk, likelihood, fits)


def on_grid_edge(result: FlightIdentification) -> list[str]:
    """The settings the likelihood chose at an end of the grid it searched (0 excepted).

    Their best value may lie beyond it: names ('process_acceleration_psd', ...) in order.
    """
    grids = {"drag_prior_relative_std": sorted({key[0] for key in result.log_likelihood}),
             "process_acceleration_psd": sorted({key[1] for key in result.log_likelihood}),
             "drag_random_walk": sorted({key[2] for key in result.log_likelihood})}
    return [name for name, grid in grids.items()
            if len(grid) > 1 and getattr(result, name) in (grid[0], grid[-1])
            and getattr(result, name) != 0]
