"""Track predictors: the paper's ballistic fit and our drag-aware EKF."""

from pathlib import Path

import numpy as np
import pytest

from drake_catch.contracts import Detection, Sensor, Track
from drake_catch.frames import GRAVITY_M_S2
from drake_catch.prediction.ballistic import (
    ballistic_intercept,
    depth_curve_intercept,
    robust_ballistic_fit,
)
from drake_catch.prediction.ekf import DragEkf, FilterState
from drake_catch.scenario import AerodynamicsConfig, EkfConfig, ThrowConfig, load_scenario
from drake_catch.world.aerodynamics import drag_constant_per_m, propagate, propagate_to_plane
from drake_catch.world.thrower import sample_throw
from tests.simulation import estimate_after

SCENARIOS = Path(__file__).resolve().parent.parent / "examples" / "scenarios"

K = drag_constant_per_m(AerodynamicsConfig(), 0.15)


def _track(throw, k, times, noise_m=0.0, seed=0, sensor=Sensor.CAMERA):
    rng = np.random.default_rng(seed)
    detections = []
    for t in times:
        p, _ = propagate(throw.position_m, throw.velocity_m_s, k, float(t))
        p = p + rng.normal(0.0, noise_m, 3) if noise_m else p
        covariance = tuple((max(noise_m, 0.005) ** 2 * np.eye(3)).ravel())
        detections.append(Detection(float(t), tuple(map(float, p)), sensor, covariance))
    return Track(tuple(detections))


def test_ballistic_recovers_the_exact_intercept_without_noise_or_drag():
    throw = sample_throw(ThrowConfig(), 6.70, [0.0, 0.3], 0.0, seed=3)  # drag-free aim
    track = _track(throw, 0.0, np.arange(0.0, 0.8, 1 / 30))
    point, arrival = ballistic_intercept(track)
    assert np.linalg.norm(np.subtract(point, throw.aim_xy_m)) < 1e-3
    assert arrival == pytest.approx(throw.intended_flight_time_s, abs=1e-6)


def test_ballistic_needs_an_incoming_flight():
    throw = sample_throw(ThrowConfig(), 6.70, [0.0, 0.3], 0.0, seed=3)
    away = Track(tuple(Detection(d.capture_time_s, (0.0, 0.0, d.capture_time_s), Sensor.RADAR)
                       for d in _track(throw, 0.0, [0.0, 0.1, 0.2]).detections))
    assert ballistic_intercept(away) is None


def test_ekf_converges_on_noise_free_drag_flight():
    throw = sample_throw(ThrowConfig(), 6.70, [0.0, 0.3], K, seed=5)
    track = _track(throw, K, np.arange(0.0, 0.7, 1 / 30))
    point, arrival, *_ = DragEkf(EkfConfig(), K).intercept(track)
    assert np.linalg.norm(np.subtract(point, throw.aim_xy_m)) < 0.01
    assert arrival == pytest.approx(throw.intended_flight_time_s, abs=0.01)


def test_ekf_gates_outliers():
    throw = sample_throw(ThrowConfig(), 5.12, [0.0, 0.3], K, seed=8)
    clean = _track(throw, K, np.arange(0.0, 0.6, 1 / 30), noise_m=0.02, seed=1)
    ghosts = tuple(Detection(t, (0.3, -0.2, 0.6), Sensor.RADAR, tuple((0.05**2 * np.eye(3))
                                                                    .ravel()))
                   for t in (0.2, 0.3, 0.45))
    dirty = Track(tuple(sorted(clean.detections + ghosts, key=lambda d: d.capture_time_s)))
    ekf = DragEkf(EkfConfig(), K)
    result = ekf.run(dirty)
    assert result.rejected >= 3
    a, *_ = ekf.intercept(clean)
    b, *_ = ekf.intercept(dirty)
    assert np.linalg.norm(np.subtract(a, b)) < 0.02


def test_robust_fit_drops_far_points():
    throw = sample_throw(ThrowConfig(), 5.12, [0.0, 0.3], 0.0, seed=2)
    track = _track(throw, 0.0, np.arange(0.0, 0.5, 1 / 30))
    bad = Detection(0.25, (2.0, -1.0, 0.5), Sensor.RADAR)
    mixed = Track(tuple(sorted(track.detections + (bad,), key=lambda d: d.capture_time_s)))
    _, inliers = robust_ballistic_fit(mixed)
    assert inliers.sum() == len(track.detections) and not inliers[
        [d.position_m for d in mixed.detections].index(bad.position_m)]


def latest_published(estimate, track: Track, cutoff_s: float):
    """The newest estimate the predictor would have published from detections captured
    up to cutoff_s: it is asked after each detection, and a None answer leaves the
    previous estimate standing (as in the closed loop)."""
    latest = None
    detections = [d for d in track.detections if d.capture_time_s <= cutoff_s]
    for n in range(4, len(detections) + 1):
        answer = estimate(Track(tuple(detections[:n])))
        latest = answer if answer is not None else latest
    return latest


@pytest.mark.slow  # the session's 121 s of recorded sensor throws
def test_ekf_error_300_ms_before_arrival_is_near_its_measured_value_and_under_half_the_fits(
        ekf_runs):
    """Both predictors see the same recorded tracks of the default scenario (D435 and
    IWR1443 through the paper's colour and radar filters, calibration errors included).
    For each throw we take the detections captured up to 300 ms before the true plane
    crossing, and the newest estimate each predictor would have published from them; its
    error is the distance to the true crossing. We compare the medians over the throws."""
    cell, runs = ekf_runs
    ekf = DragEkf(cell.scenario.predictor.ekf, cell.drag_constant_per_m)
    errors = {"ekf": [], "ballistic": []}
    for throw, outcome, _, _, track in runs:
        cutoff = outcome.time_of_flight_s - 0.3
        truth = np.asarray(throw.aim_xy_m)
        for name, estimate in (("ekf", ekf.intercept), ("ballistic", ballistic_intercept)):
            answer = latest_published(estimate, track, cutoff)
            errors[name].append(np.inf if answer is None else
                                float(np.linalg.norm(np.subtract(answer[0], truth))))
    # Both answer on every throw (a missing answer counts as an infinite error), and
    # the EKF's median stays near its measured 4.9 cm (drake-catch 0.5.0; the
    # ballistic fit's: 33.9 cm).
    assert all(np.isfinite(errors["ekf"])) and all(np.isfinite(errors["ballistic"]))
    ekf_median, ballistic_median = np.median(errors["ekf"]), np.median(errors["ballistic"])
    assert ekf_median <= 0.06, ekf_median
    assert ekf_median <= 0.5 * ballistic_median, (ekf_median, ballistic_median)


def test_ekf_crossing_matches_the_analytic_drag_free_flight_and_a_fine_integration():
    p, v = np.array([0.3, 1.5, 5.5]), np.array([-0.3, 3.0, -6.5])
    # Drag-free: Z is linear in time, X and Y follow from it in closed form.
    t = (-0.4 - p[2]) / v[2]
    crossing = DragEkf._crossing(np.array([*p, *v, 0.0]))
    assert crossing.time_to_cross_s == pytest.approx(t, abs=1e-9)
    expected = p[:2] + v[:2] * t + np.array([0.0, -0.5 * GRAVITY_M_S2 * t * t])
    assert np.allclose(crossing.position_m[:2], expected, atol=1e-8)
    # With drag: the same as RK4 at a 1 ms step, to well below a micrometre.
    k = 0.05
    fine = propagate_to_plane(p, v, k, -0.4, step_s=0.001)
    coarse = DragEkf._crossing(np.array([*p, *v, k]))
    assert np.allclose(coarse.position_m, fine.position_m, atol=1e-7)
    assert coarse.time_to_cross_s == pytest.approx(fine.time_to_cross_s, abs=1e-8)


def _final_and_early_errors(ekf: DragEkf, runs, lead_s: float = 0.3):
    """Per throw: the error of the estimate from all detections, and from those captured
    up to `lead_s` before the true crossing (the filter stepped once per detection)."""
    final, early = [], []
    for _, outcome, _, _, track in runs:
        state, before = FilterState(), None
        for d in sorted(track.detections, key=lambda d: d.capture_time_s):
            state = ekf.step(state, d)
            if d.capture_time_s <= outcome.time_of_flight_s - lead_s:
                before = ekf.prediction(state.result()) or before
        truth = np.asarray(outcome.crossing_xy_m)
        final.append(np.linalg.norm(ekf.prediction(state.result()).point_m - truth))
        early.append(np.linalg.norm(before.point_m - truth))
    return np.median(final), np.median(early)


@pytest.mark.slow  # the session's 121 s of recorded sensor throws
def test_the_identified_flight_model_beats_the_generic_prior_on_the_same_tracks(ekf_runs):
    """The EKF with the flight model `identify-flight` measured (identified_flight.yaml)
    against the default's generic one (Cd 0.8-1.2, 0.3 m/s^2/sqrt(Hz)), on the same
    recorded tracks of the default scenario: the estimate from all of a throw's
    detections against its true crossing, and the one 300 ms before the crossing."""
    cell, runs = ekf_runs
    identified = load_scenario(SCENARIOS / "identified_flight.yaml").predictor.ekf
    default_final, default_early = _final_and_early_errors(
        DragEkf(cell.scenario.predictor.ekf, cell.drag_constant_per_m), runs)
    final, early = _final_and_early_errors(DragEkf(identified, cell.drag_constant_per_m), runs)
    # Measured on these 20 seeds (drake-catch 0.9.0): final 2.8 cm against 4.3 cm, 300 ms
    # before the crossing 3.1 cm against 4.6 cm.
    assert final <= 0.033 and early <= 0.036, (final, early)
    assert final <= 0.8 * default_final and early <= 0.8 * default_early


def test_the_drag_free_state_after_a_time_is_the_parabola():
    # Written out per axis: x and z move uniformly, y falls by g t^2 / 2.
    from drake_catch.prediction.ballistic import drag_free_state_after

    p0, v0, t = np.array([0.1, 1.2, 4.0]), np.array([0.3, 2.5, -9.0]), 0.3
    p, v = drag_free_state_after(p0, v0, t)
    np.testing.assert_allclose(p, [0.1 + 0.3 * t, 1.2 + 2.5 * t - GRAVITY_M_S2 * t**2 / 2,
                                   4.0 - 9.0 * t], atol=1e-12)
    np.testing.assert_allclose(v, [0.3, 2.5 - GRAVITY_M_S2 * t, -9.0], atol=1e-12)


def test_a_fit_needs_detections_at_two_different_times():
    from drake_catch.prediction.ballistic import fit_ballistic

    same_time = Track((Detection(0.2, (0.0, 1.0, 3.0), Sensor.CAMERA),
                       Detection(0.2, (0.01, 1.0, 3.0), Sensor.RADAR)))
    assert fit_ballistic(same_time) is None
    assert ballistic_intercept(same_time) is None


def test_a_flight_that_does_not_approach_the_plane_has_no_intercept():
    # Standing still in depth, or receding slowly (under 1 m/s), crosses nothing.
    for vz in (0.0, 0.5):
        track = Track(tuple(Detection(t, (0.0, 1.0 - GRAVITY_M_S2 * t * t / 2, 3.0 + vz * t),
                                      Sensor.CAMERA) for t in (0.0, 0.05, 0.1, 0.15)))
        assert ballistic_intercept(track) is None


def test_the_robust_fit_works_from_three_points_and_drops_an_outlier_late_in_the_flight():
    throw = sample_throw(ThrowConfig(), 5.12, [0.0, 0.3], 0.0, seed=2)
    three = _track(throw, 0.0, [0.5, 0.55, 0.6])
    fit, inliers = robust_ballistic_fit(three)
    assert fit is not None and inliers.all()
    # Times far from zero: the residuals are taken from the fit's own start time.
    track = _track(throw, 0.0, 0.5 + np.arange(0.0, 0.4, 1 / 30))
    bad = Detection(0.7, (0.6, 0.0, 0.0), Sensor.RADAR)
    mixed = Track(tuple(sorted(track.detections + (bad,), key=lambda d: d.capture_time_s)))
    (p0, v0, t0), inliers = robust_ballistic_fit(mixed)
    assert inliers.sum() == len(track.detections)
    assert not inliers[[d.position_m for d in mixed.detections].index(bad.position_m)]
    # The default floor: a point 30 cm off a clean flight is dropped, 20 cm kept.
    for offset_m, kept in ((0.30, False), (0.20, True)):
        p = np.add(track.detections[6].position_m, (offset_m, 0.0, 0.0))
        shifted = Detection(track.detections[6].capture_time_s, tuple(p), Sensor.RADAR)
        detections = track.detections[:6] + (shifted,) + track.detections[7:]
        _, inliers = robust_ballistic_fit(Track(detections))
        assert bool(inliers[6]) is kept


def test_the_robust_fit_drops_points_beyond_three_median_residuals():
    # Alternating 1 cm offsets in X; with no floor, a point 2.8 cm off there lies 3.6
    # median residuals from the fit (dropped: beyond three), one 2.0 cm off 2.4 (kept).
    times = np.arange(0.0, 0.5, 1 / 30)
    clean = [(0.01 * (-1) ** i, 1.0 + 3.0 * t - GRAVITY_M_S2 * t * t / 2, 5.0 - 9.0 * t)
             for i, t in enumerate(times)]
    for offset_m, kept in ((0.028, False), (0.020, True)):
        points = list(clean)
        points[7] = (offset_m, *clean[7][1:])
        track = Track(tuple(Detection(float(t), p, Sensor.CAMERA) for t, p in zip(times, points)))
        _, inliers = robust_ballistic_fit(track, floor_m=0.0)
        assert bool(inliers[7]) is kept
        assert inliers.sum() == len(times) - (0 if kept else 1)


def test_the_registrys_ballistic_publishes_the_fit_of_the_same_track():
    from drake_catch.contracts import InterceptEstimate
    from drake_catch.prediction.ballistic import build_ballistic_predictor, offline_ballistic
    from drake_catch.registry import PredictorBuildContext
    from drake_catch.scenario import Scenario

    scenario = Scenario()
    scenario.predictor.latency.preset = "fixed"  # 0 s: published at its check
    throw = sample_throw(ThrowConfig(), 6.70, [0.0, 0.3], 0.0, seed=3)
    times = np.arange(0.0, 0.4, 1 / 30)
    track = _track(throw, 0.0, times, noise_m=0.01, seed=4)
    point, arrival = ballistic_intercept(track)
    predictor = build_ballistic_predictor(PredictorBuildContext(scenario, K, None,
                                                                lambda *_: 0.0))
    estimate = estimate_after(predictor, track, float(times[-1]) + 0.02)
    assert isinstance(estimate, InterceptEstimate) and estimate.predictor == "ballistic"
    assert estimate.point_m == pytest.approx(point, abs=1e-12)
    assert estimate.arrival_time_s == pytest.approx(arrival, abs=1e-12)
    assert offline_ballistic(K, 5)(track) == (point, arrival)


def test_the_depth_reading_recovers_the_exact_intercept_without_noise_or_drag():
    # Drag-free, Z is linear in time, so Y(Z) is exactly a parabola and X(Z) a line.
    throw = sample_throw(ThrowConfig(), 6.70, [0.0, 0.3], 0.0, seed=3)
    track = _track(throw, 0.0, np.arange(0.0, 0.8, 1 / 30))
    point, arrival = depth_curve_intercept(track)
    assert np.linalg.norm(np.subtract(point, throw.aim_xy_m)) < 1e-6
    assert arrival == pytest.approx(throw.intended_flight_time_s, abs=1e-9)


def test_the_depth_readings_point_does_not_depend_on_the_timestamps():
    # The curve lives in space: shifting or warping capture times moves only the arrival
    # time. A warp (a clock running fast) also moves the time reading's point.
    throw = sample_throw(ThrowConfig(), 6.70, [0.0, 0.3], K, seed=3)
    track = _track(throw, K, np.arange(0.0, 0.7, 1 / 30), noise_m=0.01, seed=5)
    point, arrival = depth_curve_intercept(track)
    for retime in (lambda t: t + 0.03, lambda t: t + 0.05 * t * t):
        late = Track(tuple(Detection(retime(d.capture_time_s), d.position_m, d.sensor)
                           for d in track.detections))
        late_point, late_arrival = depth_curve_intercept(late)
        assert late_point == pytest.approx(point, abs=1e-9)
        assert late_arrival != pytest.approx(arrival, abs=1e-3)
    warped = Track(tuple(Detection(d.capture_time_s * 1.05, d.position_m, d.sensor)
                         for d in track.detections))
    assert depth_curve_intercept(warped)[0] == pytest.approx(point, abs=1e-9)
    assert np.linalg.norm(np.subtract(ballistic_intercept(warped)[0],
                                      ballistic_intercept(track)[0])) > 0.01


@pytest.mark.parametrize("positions", [
    [(0.0, 1.0, 3.0), (0.0, 1.1, 3.2), (0.0, 1.2, 3.4), (0.0, 1.3, 3.6)],  # receding
    [(0.0, 1.0, 3.0), (0.0, 1.1, 2.8), (0.0, 1.2, 3.0), (0.0, 1.3, 2.8)],  # two depths
    [(0.0, 1.0, 3.0), (0.0, 1.1, 2.8)],  # two points
])
def test_the_depth_reading_refuses_what_it_cannot_fit(positions):
    track = Track(tuple(Detection(0.05 * i, p, Sensor.CAMERA) for i, p in enumerate(positions)))
    assert depth_curve_intercept(track) is None


def test_the_scenario_picks_the_ballistic_reading():
    from drake_catch.prediction.ballistic import make_ballistic_predictor
    from drake_catch.scenario import PredictorConfig

    throw = sample_throw(ThrowConfig(), 6.70, [0.0, 0.3], K, seed=3)
    track = _track(throw, K, np.arange(0.0, 0.7, 1 / 30))
    for reading, estimate in (("time", ballistic_intercept), ("depth", depth_curve_intercept)):
        predictor = make_ballistic_predictor(PredictorConfig(ballistic_curve=reading))
        assert predictor.estimate(track) == estimate(track)
