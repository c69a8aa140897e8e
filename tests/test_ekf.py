"""The drag-aware EKF against numbers computed another way, and its publish policy."""

import dataclasses
import math

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from drake_catch.contracts import (
    Detection,
    InterceptEstimate,
    NoEstimate,
    RadialVelocity,
    Sensor,
    Track,
)
from drake_catch.control.velocity_controller import time_to_reach_s, travel_time_model
from drake_catch.frames import GRAVITY_P_M_S2
from drake_catch.perception.track import insert_in_time_order
from drake_catch.prediction.ekf import (
    DragEkf,
    FilterHistory,
    FilterResult,
    FilterState,
    _flow,
    _jacobian,
    build_ekf_predictor,
    offline_ekf,
    prior_drag_per_m,
)
from drake_catch.prediction.publish_policy import PublishPolicy
from drake_catch.prediction.track_predictor import TrackPredictor
from drake_catch.registry import PredictorBuildContext
from drake_catch.scenario import (
    AerodynamicsConfig,
    ControllerConfig,
    EkfConfig,
    PredictorConfig,
    Scenario,
    ScenarioError,
    ThrowConfig,
    validate_scenario,
)
from drake_catch.world.aerodynamics import drag_constant_per_m, propagate
from drake_catch.world.thrower import sample_throw
from tests.simulation import estimate_after

K = drag_constant_per_m(AerodynamicsConfig(), 0.15)
TIMES = np.arange(0.0, 0.6, 1 / 30)


def _flight(seed: int, k: float = K, distance_m: float = 6.70):
    return sample_throw(ThrowConfig(), distance_m, [0.0, 0.3], k, seed=seed)


def _detections(throw, k, times, std_m, rng, sensor=Sensor.CAMERA):
    covariance = tuple((std_m**2 * np.eye(3)).ravel())
    out = []
    for t in times:
        p, _ = propagate(throw.position_m, throw.velocity_m_s, k, float(t))
        noisy = p + rng.normal(0.0, std_m, 3) if std_m else p
        out.append(Detection(float(t), tuple(map(float, noisy)), sensor, covariance))
    return out


def central_differences(f, x: np.ndarray, step: float) -> np.ndarray:
    """The Jacobian of f at x by central differences, one column per component of x."""
    columns = []
    for i in range(len(x)):
        dx = np.zeros(len(x))
        dx[i] = step
        columns.append((f(x + dx) - f(x - dx)) / (2 * step))
    return np.column_stack(columns)


def test_jacobian_matches_finite_differences_of_the_flow():
    x = np.array([0.1, 1.2, 4.0, -0.4, 3.1, -7.5, 0.03])
    assert np.allclose(_jacobian(x), central_differences(_flow, x, 1e-6), atol=1e-7)


def test_without_drag_or_process_noise_the_filter_is_the_weighted_least_squares_fit():
    config = EkfConfig(process_acceleration_psd=0.0, drag_random_walk=0.0,
                       gate_chi2=1e9, camera_surface_offset_m=0.0)
    ekf = DragEkf(config, 0.0)  # k = 0 with zero prior spread: drag-free
    rng = np.random.default_rng(2)
    throw = _flight(4, k=0.0)
    detections = _detections(throw, 0.0, TIMES, 0.0, rng)
    # Different noise per point, so that the weighting matters.
    stds = rng.uniform(0.01, 0.05, len(detections))
    detections = tuple(dataclasses.replace(
        d, position_m=tuple(np.asarray(d.position_m) + rng.normal(0, s, 3)),
        covariance_m2=tuple((s**2 * np.eye(3)).ravel())) for d, s in zip(detections, stds))
    result = ekf.run(Track(detections))
    # The same problem in one solve: the start's prior (the recursive filter starts from
    # its first 4 detections) plus every detection, on the unknown (p, v) at the start
    # time; gravity known.
    x0, P0, _, t0, first = ekf._start(detections[:4])
    rows, rhs, weights = [np.eye(6)], [x0[:6]], [np.linalg.inv(P0[:6, :6])]
    for d, s in zip(detections[first:], stds[first:]):
        dt = d.capture_time_s - t0
        rows.append(np.hstack([np.eye(3), dt * np.eye(3)]))
        rhs.append(np.asarray(d.position_m) - 0.5 * GRAVITY_P_M_S2 * dt * dt)
        weights.append(np.eye(3) / s**2)
    normal = sum(A.T @ W @ A for A, W in zip(rows, weights))
    theta = np.linalg.solve(normal, sum(A.T @ W @ b for A, W, b in zip(rows, weights, rhs)))
    dt = result.time_s - t0
    p = theta[:3] + theta[3:] * dt + 0.5 * GRAVITY_P_M_S2 * dt * dt
    v = theta[3:] + GRAVITY_P_M_S2 * dt
    assert np.allclose(result.x[:3], p, atol=1e-6)
    assert np.allclose(result.x[3:6], v, atol=1e-6)


def test_normalised_estimation_error_is_within_its_chi_square_bounds():
    # Flights with exactly the filter's model: drag at the nominal k, 2 cm noise, no
    # unmodelled acceleration, so the process noise is switched off too.
    config = EkfConfig(process_acceleration_psd=0.0, drag_random_walk=1e-6,
                       camera_surface_offset_m=0.0)
    ekf = DragEkf(config, K)
    nees = []
    for seed in range(60):
        rng = np.random.default_rng(100 + seed)
        throw = _flight(seed, distance_m=(5.12, 6.70)[seed % 2])
        result = ekf.run(Track(tuple(_detections(throw, K, TIMES, 0.02, rng))))
        p, v = propagate(throw.position_m, throw.velocity_m_s, K, result.time_s)
        error = result.x[:6] - np.concatenate([p, v])
        nees.append(error @ np.linalg.solve(result.P[:6, :6], error))
    # Mean of 60 chi-square(6) draws: 95 % of such means lie in [4.7, 7.5].
    assert 4.7 <= np.mean(nees) <= 7.5


def test_a_filter_started_on_ghosts_restarts_on_the_flight():
    rng = np.random.default_rng(5)
    throw = _flight(7)
    flight = _detections(throw, K, TIMES, 0.02, rng)
    # Five consistent ghost points first (a reflection moving the wrong way), so the
    # robust start locks onto them if it must choose among the first points.
    ghosts = [Detection(float(t), (1.0 + t, 0.2, 3.0 + 0.5 * t), Sensor.RADAR,
                        tuple((0.02**2 * np.eye(3)).ravel())) for t in TIMES[:5] - 0.2]
    # Both sensors from the start, so the ghosts reach the robust start.
    ekf = DragEkf(EkfConfig(radar_after_camera_updates=0), K)
    locked = ekf.run(Track(tuple(ghosts + flight[:8])))
    result = ekf.run(Track(tuple(ghosts + flight)))
    truth, _ = propagate(throw.position_m, throw.velocity_m_s, K, result.time_s)
    assert result.restarts >= 1
    assert np.linalg.norm(result.x[:3] - truth) < 0.05
    assert locked is not None


def test_a_camera_first_start_keeps_early_radar_ghosts_out():
    """The same ghosts, with the default camera-first start: the flight starts from the
    camera, the ghosts come before the radar may join, and no restart is needed."""
    rng = np.random.default_rng(5)
    throw = _flight(7)
    flight = _detections(throw, K, TIMES, 0.02, rng)
    ghosts = [Detection(float(t), (1.0 + t, 0.2, 3.0 + 0.5 * t), Sensor.RADAR,
                        tuple((0.02**2 * np.eye(3)).ravel())) for t in TIMES[:5] - 0.2]
    config = EkfConfig()
    assert config.radar_after_camera_updates > 0
    result = DragEkf(config, K).run(Track(tuple(ghosts + flight)))
    truth, _ = propagate(throw.position_m, throw.velocity_m_s, K, result.time_s)
    assert result.restarts == 0
    assert result.used == len(flight)
    assert np.linalg.norm(result.x[:3] - truth) < 0.05


def test_radar_joins_after_the_configured_camera_updates():
    """Radar detections interleaved with the camera's: the first ones, captured before
    `radar_after_camera_updates` camera updates, are not fused."""
    rng = np.random.default_rng(9)
    throw = _flight(4)
    camera = _detections(throw, K, TIMES, 0.01, rng)
    radar = _detections(throw, K, TIMES + 0.005, 0.01, rng, sensor=Sensor.RADAR)
    # Radar detection k comes 5 ms after camera detection k, so k + 1 camera updates
    # precede it: it is fused when k + 1 >= wait.
    for wait, expected_radar in ((0, len(radar)), (3, len(radar) - 2), (6, len(radar) - 5)):
        result = DragEkf(EkfConfig(radar_after_camera_updates=wait), K).run(
            Track(tuple(camera + radar)))
        assert result.used == len(camera) + expected_radar, wait


def test_out_of_order_detections_give_the_same_estimate_as_sorted_ones():
    rng = np.random.default_rng(6)
    detections = _detections(_flight(8), K, TIMES, 0.02, rng)
    shuffled = list(detections)
    rng.shuffle(shuffled)
    ekf = DragEkf(EkfConfig(), K)
    a, b = ekf.intercept(Track(tuple(detections))), ekf.intercept(Track(tuple(shuffled)))
    assert a == b


def _arriving_late(detections, rng):
    """The collector's tracks as detections arrive, each up to 3 captures late."""
    order = sorted(range(len(detections)), key=lambda i: i + rng.uniform(0.0, 3.0))
    track, tracks = Track(), []
    for i in order:
        track = insert_in_time_order(track, detections[i])
        tracks.append(track)
    return order, tracks


def test_the_recursive_filter_on_late_arrivals_equals_the_filter_on_the_sorted_track():
    rng = np.random.default_rng(12)
    detections = _detections(_flight(3), K, TIMES, 0.02, rng)
    order, tracks = _arriving_late(detections, rng)
    assert order != sorted(order)  # some do arrive late
    ekf = DragEkf(EkfConfig(), K)
    history = FilterHistory()
    for track in tracks:
        history = ekf.follow(track, history)
    sorted_result = ekf.run(Track(tuple(detections)))
    result = history.latest().result()
    assert np.array_equal(result.x, sorted_result.x)
    assert np.array_equal(result.P, sorted_result.P)
    assert ekf.prediction(result) == ekf.intercept(Track(tuple(detections)))


def test_each_new_detection_is_one_filter_step_and_a_late_one_refilters_only_after_it():
    rng = np.random.default_rng(13)
    detections = _detections(_flight(5), K, TIMES, 0.02, rng)
    ekf = DragEkf(EkfConfig(), K)
    steps = []
    real_step = ekf.step
    ekf.step = lambda state, d, init_points=4: steps.append(d) or real_step(state, d,
                                                                           init_points)
    history = FilterHistory()
    for n in range(1, len(detections) + 1):
        if n == 10:
            continue  # the tenth arrives last
        before = len(steps)
        history = ekf.follow(Track(tuple(d for d in detections[:n] if d is not
                                         detections[9])), history)
        assert len(steps) - before == 1
    kept = history.states[:9]
    before = len(steps)
    history = ekf.follow(Track(tuple(detections)), history)
    assert len(steps) - before == len(detections) - 9  # the late one and every later one
    assert all(a is b for a, b in zip(history.states[:9], kept))
    assert ekf.follow(Track(tuple(detections)), history) is history  # nothing new


RADAR_POSITION_M = np.array([0.08, -0.05, 0.0])


def _radar_track(throw, rng, period_m_s, alias: float):
    """Radar detections (5 cm) with Doppler readings (0.15 m/s), shifted by `alias`."""
    radar = RADAR_POSITION_M
    plain, doppler = [], []
    for d in _detections(throw, K, TIMES, 0.05, rng, Sensor.RADAR):
        p, v = propagate(throw.position_m, throw.velocity_m_s, K, d.capture_time_s)
        u = (p - radar) / np.linalg.norm(p - radar)
        reading = float(u @ v + rng.normal(0.0, 0.15)) + alias
        base = dataclasses.replace(d, sensor_position_m=tuple(radar))
        plain.append(base)
        doppler.append(dataclasses.replace(
            base, radial_velocity=RadialVelocity(reading, 0.15, period_m_s)))
    return Track(tuple(plain)), Track(tuple(doppler))


def test_doppler_cuts_the_velocity_error_along_the_line_of_sight():
    ekf = DragEkf(EkfConfig(), K)
    errors, sigmas = {"plain": [], "doppler": []}, {"plain": [], "doppler": []}
    for seed in range(20):
        throw = _flight(seed)
        plain, doppler = _radar_track(throw, np.random.default_rng(seed), 0.0, 0.0)
        for name, track in (("plain", plain), ("doppler", doppler)):
            result = ekf.run(track)
            p, v = propagate(throw.position_m, throw.velocity_m_s, K, result.time_s)
            u = (p - RADAR_POSITION_M) / np.linalg.norm(p - RADAR_POSITION_M)
            errors[name].append(float(u @ (result.x[3:6] - v)))
            sigmas[name].append(float(np.sqrt(u @ result.P[3:6, 3:6] @ u)))
    rms = {name: float(np.sqrt(np.mean(np.square(e)))) for name, e in errors.items()}
    assert rms["doppler"] < 0.8 * rms["plain"]
    assert np.median(sigmas["doppler"]) < 0.6 * np.median(sigmas["plain"])


def test_an_aliased_doppler_reading_gives_the_same_estimate():
    throw = _flight(3)
    _, direct = _radar_track(throw, np.random.default_rng(1), 16.2, 0.0)
    _, aliased = _radar_track(throw, np.random.default_rng(1), 16.2, -16.2)
    ekf = DragEkf(EkfConfig(), K)
    assert np.allclose(ekf.run(direct).x, ekf.run(aliased).x)


POLICY = PublishPolicy(EkfConfig(), travel_time_model(ControllerConfig()), (0.0, 0.3),
                      latency_s=0.176)


@pytest.mark.parametrize("std_m, arrival_s, published, expected", [
    (0.05, 1.0, False, True),  # known well enough
    (None, 1.0, False, True),  # a predictor without a sigma
    (math.inf, 0.5, True, False),  # no sigma at all
    (0.15, 1.0, False, False),  # uncertain, and there is still time
    (0.15, 0.5, False, True),  # uncertain, but the arm must start now
    (0.25, 0.5, False, False),  # the arm must start, but the estimate is too uncertain
    (0.15, 1.0, True, True),  # after the first, every estimate refines the goal
    (0.25, 1.0, True, False),  # but none less certain than deadline_max_std_m
])
def test_publish_policy(std_m, arrival_s, published, expected):
    assert POLICY.should_publish((0.0, 0.1), arrival_s, std_m, 0.0, published) is expected


def test_a_point_near_home_is_published_once_the_deadline_comes():
    # 2 cm from home: the arm needs no time, so only the latency and margin count.
    assert not POLICY.should_publish((0.0, 0.28), 0.30, 0.15, 0.0, False)
    assert POLICY.should_publish((0.0, 0.28), 0.27, 0.15, 0.0, False)


def test_every_threshold_of_the_policy_is_inclusive():
    """At exactly each threshold the documented side wins (sigma <= publish_intercept_std_m
    publishes; sigma <= deadline_max_std_m may; slack <= deadline_margin_s is the deadline).
    Found by mutation testing: each `<=` turned into `<` survived the tests above."""
    config = EkfConfig()
    assert POLICY.should_publish((0.0, 0.1), 9.0, config.publish_intercept_std_m, 0.0, False)
    assert POLICY.should_publish((0.0, 0.1), 9.0, config.deadline_max_std_m, 0.0, True)
    # No travel, and times exact in binary: the slack is exactly the margin at 0.375 s.
    exact = dataclasses.replace(POLICY, config=EkfConfig(deadline_margin_s=0.125),
                                latency_s=0.25, travel_time_s=lambda start, goal, tol: 0.0)
    std_m = 0.5 * (config.publish_intercept_std_m + config.deadline_max_std_m)
    assert exact.should_publish((0.0, 0.3), 0.375, std_m, 0.0, False)
    assert not exact.should_publish((0.0, 0.3), 0.375 + 2.0 ** -20, std_m, 0.0, False)


def test_the_sigma_policy_publishes_only_below_its_threshold():
    policy = dataclasses.replace(POLICY, config=EkfConfig(publish_policy="sigma"))
    assert not policy.should_publish((0.0, 0.1), 0.3, 0.15, 0.0, True)
    assert policy.should_publish((0.0, 0.1), 0.3, 0.09, 0.0, False)


def test_time_to_reach_matches_the_closed_form_without_an_acceleration_limit():
    config = ControllerConfig(max_acceleration_m_s2=1e9)
    # Saturated at 1.7 m/s until the proportional command drops below it, then an
    # exponential approach at 8/s down to the tolerance.
    d, tolerance = 0.4, 0.03
    knee = config.max_speed_m_s / config.gain_per_s
    expected = (d - knee) / config.max_speed_m_s + math.log(knee / tolerance) / config.gain_per_s
    got = time_to_reach_s(np.zeros(2), np.array([d, 0.0]), config, tolerance, step_s=1e-4)
    assert got == pytest.approx(expected, abs=0.003)


@pytest.mark.parametrize("key, value", [
    ("latency.measured_min_s", -0.01), ("latency.paper_max_s", math.nan),
    ("latency.measured_max_s", math.inf), ("ekf.radar_covariance_scale", -1.0),
    ("ekf.publish_intercept_std_m", 0.0), ("ekf.publish_policy", "sometimes"),
    ("ekf.restart_window", 2), ("ekf.camera_surface_offset_m", math.nan),
    ("ekf.camera_centre_spread_m", -0.01), ("ekf.deadline_reach", "fast"),
    ("ekf.crossing_prior_mean_xy_m", [0.0, 0.3]), ("ekf.crossing_prior_std_xy_m", [0.1, 0.1]),
])
def test_bad_predictor_settings_are_scenario_errors(key, value):
    scenario = Scenario()
    section, name = key.split(".")
    setattr(getattr(scenario.predictor, section), name, value)
    with pytest.raises(ScenarioError, match=name):
        validate_scenario(scenario)


def test_a_flight_that_stops_coming_in_restarts_from_the_recent_detections():
    # Points that recede (+Z): no start can make them an incoming flight.
    receding = tuple(Detection(float(t), (0.0, 1.0, 2.0 + 3.0 * t), Sensor.CAMERA,
                               tuple((0.02**2 * np.eye(3)).ravel())) for t in TIMES)
    ekf = DragEkf(EkfConfig(), K)
    window = EkfConfig().restart_window
    before = ekf.run(Track(receding[:window - 1]))
    assert before.restarts == 0 and before.x[5] > 0  # too few detections to restart from
    result = ekf.run(Track(receding))
    assert result.restarts >= 1 and result.x[5] > 0
    assert DragEkf(EkfConfig(), K).intercept(Track(receding)) is None


def test_a_held_back_prediction_is_published_when_its_deadline_comes():
    config = PredictorConfig(name="ekf")
    config.latency.preset = "fixed"
    # One detection burst at t = 0, then nothing: an uncertain point 20 cm from home
    # whose deadline (arrival 0.6 s, travel 0.29 s, margin 0.1 s) is about t = 0.21 s.
    track = Track(tuple(Detection(0.0, (0.0, 1.0, 4.0), Sensor.CAMERA) for _ in range(4)))
    predictor = TrackPredictor("ekf", config, lambda _: ((0.0, 0.1), 0.6, 0.15),
                               dataclasses.replace(POLICY, latency_s=0.0))
    builder = DiagramBuilder()
    builder.AddSystem(predictor)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = predictor.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    predictor.GetInputPort("track").FixValue(context, track)
    simulator.AdvanceTo(0.15)
    assert predictor.publisher_state(context).cycles == 0
    simulator.AdvanceTo(0.3)
    assert predictor.publisher_state(context).cycles == 1


@pytest.mark.parametrize("drag_factor", [0.7, 1.4])
def test_the_drag_estimate_converges_toward_the_true_drag(drag_factor):
    # Flights with 30 % less or 40 % more drag than the filter's nominal toy (beyond the
    # prior's 25 %), seen at 60 Hz with 5 mm noise for 0.85 s.
    times = np.arange(0.0, 0.85, 1 / 60)
    errors = []
    for seed in range(10):
        rng = np.random.default_rng(seed)
        throw = _flight(seed, k=drag_factor * K)
        track = Track(tuple(_detections(throw, drag_factor * K, times, 0.005, rng)))
        result = DragEkf(EkfConfig(camera_surface_offset_m=0.0), K).run(track)
        errors.append(abs(result.x[6] / (drag_factor * K) - 1.0))
    nominal_error = abs(1.0 / drag_factor - 1.0)  # 0.43 and 0.29
    assert np.median(errors) < 0.1
    assert max(errors) < 0.5 * nominal_error


def test_detections_at_or_behind_the_plane_margin_are_rejected_and_change_nothing():
    rng = np.random.default_rng(8)
    throw = _flight(8)
    flight = _detections(throw, K, TIMES, 0.02, rng)
    covariance = flight[0].covariance_m2
    # Points near the robot (Z = -0.25 to -0.6: the arm, the basket, a bounce), mixed in.
    near_robot = [Detection(float(t), (0.0, 0.3, z), Sensor.CAMERA, covariance)
                  for t, z in zip(TIMES[5::4], np.linspace(-0.25, -0.6, 8))]
    ekf = DragEkf(EkfConfig(), K)
    clean = ekf.run(Track(tuple(flight)))
    mixed = ekf.run(Track(tuple(flight + near_robot)))
    assert mixed.rejected == clean.rejected + len(near_robot)
    assert np.allclose(mixed.x, clean.x) and np.allclose(mixed.P, clean.P)


def test_a_non_finite_detection_is_rejected_and_changes_nothing():
    rng = np.random.default_rng(9)
    throw = _flight(9)
    flight = _detections(throw, K, TIMES, 0.02, rng)
    broken = [dataclasses.replace(flight[3], position_m=(math.nan, 1.0, 3.0)),
              dataclasses.replace(flight[7], capture_time_s=math.inf)]
    ekf = DragEkf(EkfConfig(), K)
    clean = ekf.run(Track(tuple(flight)))
    mixed = ekf.run(Track(tuple(flight[:5] + broken + flight[5:])))
    assert np.all(np.isfinite(mixed.x))
    assert mixed.rejected == clean.rejected + 2
    assert np.allclose(mixed.x, clean.x) and np.allclose(mixed.P, clean.P)
    assert ekf.intercept(Track(tuple(flight[:5] + broken + flight[5:]))) is not None


def _circling_offset_detections(throw, rng, offset_m: float, spin_rad_s: float, std_m: float):
    """Camera points of an elongated tumbling body: its visible middle circles the centre
    of mass at offset_m, about a random axis through it, plus white noise."""
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    u = np.cross(axis, rng.normal(size=3))
    u /= np.linalg.norm(u)
    w, phase = np.cross(axis, u), rng.uniform(0.0, 2 * np.pi)
    covariance = tuple((std_m**2 * np.eye(3)).ravel())
    out = []
    for t in TIMES:
        p, _ = propagate(throw.position_m, throw.velocity_m_s, K, float(t))
        angle = spin_rad_s * t + phase
        seen = p + offset_m * (np.cos(angle) * u + np.sin(angle) * w) + rng.normal(0, std_m, 3)
        out.append(Detection(float(t), tuple(map(float, seen)), Sensor.CAMERA, covariance))
    return out


def test_the_centre_spread_covers_a_visible_middle_that_circles_the_centre_of_mass():
    # The bottle's numbers: its body's middle 4.8 cm from its centre of mass, the median
    # spin of 10 rad/s, 1 cm camera noise. Without the spread the filter believes each
    # point to 1 cm and takes the circling for motion.
    offset_m = 0.048
    results = {}
    for spread_m in (0.0, offset_m / math.sqrt(3)):
        ekf = DragEkf(EkfConfig(camera_surface_offset_m=0.0, camera_centre_spread_m=spread_m), K)
        nees, velocity_errors = [], []
        for seed in range(40):
            rng = np.random.default_rng(200 + seed)
            throw = _flight(seed, distance_m=(5.12, 6.70)[seed % 2])
            track = Track(tuple(_circling_offset_detections(throw, rng, offset_m, 10.0, 0.01)))
            result = ekf.run(track)
            p, v = propagate(throw.position_m, throw.velocity_m_s, K, result.time_s)
            error = result.x[:6] - np.concatenate([p, v])
            nees.append(error @ np.linalg.solve(result.P[:6, :6], error))
            velocity_errors.append(np.linalg.norm(error[3:]))
        results[spread_m] = (np.mean(nees), np.median(velocity_errors))
    (nees_without, velocity_without), (nees_with, velocity_with) = results.values()
    # Measured: a mean NEES of 100 without the spread and 14 with it (6 would be honest:
    # the offset is not white), velocity errors of 0.43 and 0.29 m/s.
    assert nees_without > 5 * nees_with
    assert nees_with < 20
    assert velocity_with < 0.8 * velocity_without


def test_the_centre_spread_widens_camera_points_only():
    spread_m = 0.03
    camera = Detection(0.0, (0.0, 1.0, 4.0), Sensor.CAMERA, tuple((1e-4 * np.eye(3)).ravel()))
    radar = dataclasses.replace(camera, sensor=Sensor.RADAR)
    plain = DragEkf(EkfConfig(), K)
    spread = DragEkf(EkfConfig(camera_centre_spread_m=spread_m), K)
    np.testing.assert_allclose(spread._covariance(camera) - plain._covariance(camera),
                               spread_m**2 * np.eye(3))
    np.testing.assert_allclose(spread._covariance(radar), plain._covariance(radar))


def test_the_registrys_ekf_publishes_what_the_filter_computes_from_the_same_track():
    # build_ekf_predictor (the cell's factory, the scenario's policy and latency) and
    # offline_ekf (evaluate-predictors') against DragEkf run on the track directly.
    from drake_catch.scenario import Scenario

    scenario = Scenario()
    scenario.predictor.latency.preset = "fixed"  # 0 s: published at its check
    config = scenario.predictor
    throw = _flight(3)
    detections = _detections(throw, K, TIMES, 0.005, np.random.default_rng(2))
    track = Track(tuple(detections))
    expected = DragEkf(config.ekf, K).intercept(track, config.min_points)
    assert expected is not None and expected.std_m < config.ekf.publish_intercept_std_m

    context = PredictorBuildContext(scenario, K, None, lambda *_: 0.0)
    predictor = build_ekf_predictor(context)
    estimate = estimate_after(predictor, track, float(TIMES[-1]) + 0.02)
    assert isinstance(estimate, InterceptEstimate) and estimate.predictor == "ekf"
    assert estimate.point_m == pytest.approx(expected.point_m, abs=1e-9)
    assert estimate.arrival_time_s == pytest.approx(expected.arrival_time_s, abs=1e-9)

    offline = offline_ekf(K, config.min_points)
    assert offline(track).point_m == pytest.approx(expected.point_m, abs=1e-9)
    assert offline(Track(tuple(detections[:config.min_points - 1]))) is None
    # With another drag the offline filter answers elsewhere: k reaches it.
    assert offline_ekf(2 * K, config.min_points)(track).point_m != pytest.approx(
        expected.point_m, abs=1e-4)


def _filtered(x, sigmas, time_s=0.3):
    return FilterResult(time_s, np.asarray(x, float), np.diag(np.square(sigmas)), 12, 0)


def test_the_intercepts_sigma_is_the_spread_of_sampled_states_flown_to_the_plane():
    # Monte Carlo, independent of the filter's finite differences: states drawn from
    # N(x, P) and each flown to the plane with its own drag (world.aerodynamics); the
    # worst axis's spread of the crossings against intercept_std_m.
    from drake_catch.frames import INTERCEPTION_PLANE_Z_M
    from drake_catch.world.aerodynamics import propagate_to_plane

    ekf = DragEkf(EkfConfig(), K)
    x = [0.05, 1.6, 3.2, 0.1, 1.5, -7.5, K]
    sigmas = [0.02, 0.03, 0.04, 0.08, 0.12, 0.15, 0.1 * K]
    result = _filtered(x, sigmas)
    rng = np.random.default_rng(11)
    crossings = []
    for sample in rng.multivariate_normal(result.x, result.P, 2000):
        crossing = propagate_to_plane(sample[:3], sample[3:6], sample[6],
                                      INTERCEPTION_PLANE_Z_M, step_s=0.005)
        crossings.append(crossing.position_m[:2])
    sampled = float(np.max(np.std(np.array(crossings), axis=0)))
    # Measured: 8.16 cm stated, 8.25 cm sampled (2000 states: 1.6 % sampling error).
    assert ekf.intercept_std_m(result) == pytest.approx(sampled, rel=0.06)
    # The full crossing covariance, off-diagonal too, against the sampled one.
    sampled_covariance = np.cov(np.array(crossings).T)
    np.testing.assert_allclose(ekf.intercept_covariance(result), sampled_covariance,
                               atol=0.12 * np.max(sampled_covariance))
    # The prediction carries that sigma and the crossing's velocity.
    prediction = ekf.prediction(result)
    assert prediction.std_m == ekf.intercept_std_m(result)
    own = propagate_to_plane(result.x[:3], result.x[3:6], K, INTERCEPTION_PLANE_Z_M,
                             step_s=0.02)
    np.testing.assert_allclose(prediction.velocity_m_s, own.velocity_m_s, atol=1e-9)
    assert prediction.arrival_time_s == pytest.approx(0.3 + own.time_to_cross_s, abs=1e-9)


def test_no_prediction_for_no_state_or_a_toy_flying_away():
    ekf = DragEkf(EkfConfig(), K)
    assert ekf.prediction(None) is None
    away = _filtered([0.0, 1.5, 3.0, 0.1, 1.0, 0.5, K], [0.02] * 7)
    assert ekf.prediction(away) is None


def test_the_prediction_step_is_the_exact_white_noise_acceleration_model_without_drag():
    # With k = 0 and no uncertainty in k, the flight is a parabola and the covariance of
    # a white-noise acceleration of PSD q^2 has a closed form over any dt:
    # Phi = [[I, dt I], [0, I]], Q = q^2 [[dt^3/3 I, dt^2/2 I], [dt^2/2 I, dt I]].
    config = dataclasses.replace(EkfConfig(), drag_random_walk=0.0)
    ekf = DragEkf(config, K)
    x0 = np.array([0.1, 1.2, 3.0, 0.2, 2.5, -7.0, 0.0])
    P0 = np.diag([0.02, 0.03, 0.04, 0.1, 0.2, 0.3, 0.0]) ** 2
    P0[0, 3] = P0[3, 0] = 0.5 * 0.02 * 0.1  # a correlation, carried by Phi
    dt = 0.137  # 14 of the filter's sub-steps, the last one shorter
    x, P, _ = ekf._predict(x0, P0, dt)
    np.testing.assert_allclose(x[:3], x0[:3] + x0[3:6] * dt + 0.5 * GRAVITY_P_M_S2 * dt**2,
                               atol=1e-12)
    np.testing.assert_allclose(x[3:6], x0[3:6] + GRAVITY_P_M_S2 * dt, atol=1e-12)
    I3, Z3 = np.eye(3), np.zeros((3, 3))
    Phi = np.block([[I3, dt * I3], [Z3, I3]])
    q2 = config.process_acceleration_psd ** 2
    Q = q2 * np.block([[dt**3 / 3 * I3, dt**2 / 2 * I3], [dt**2 / 2 * I3, dt * I3]])
    np.testing.assert_allclose(P[:6, :6], Phi @ P0[:6, :6] @ Phi.T + Q, rtol=1e-9,
                               atol=1e-15)
    # The drag's random walk adds rw^2 dt to k's variance, whatever else happens.
    walk = DragEkf(dataclasses.replace(EkfConfig(), drag_random_walk=0.02), K)
    assert walk._predict(x0, P0, dt)[1][6, 6] == pytest.approx(0.02**2 * dt, rel=1e-12)


def test_the_prediction_step_flies_the_drag_flight_of_the_world_model():
    # With drag: the filter's RK4 at 10 ms sub-steps against world.aerodynamics.propagate
    # at 1 ms (its own integrator), 0.25 s of flight at 9 m/s.
    ekf = DragEkf(EkfConfig(), K)
    x0 = np.array([0.1, 1.2, 3.0, 0.2, 4.5, -7.6, K])
    x, _, _ = ekf._predict(x0, np.eye(7) * 1e-4, 0.25)
    p, v = propagate(x0[:3], x0[3:6], K, 0.25, step_s=0.001)
    np.testing.assert_allclose(x[:3], p, atol=1e-8)
    np.testing.assert_allclose(x[3:6], v, atol=1e-7)
    assert x[6] == K


def test_a_camera_detection_is_moved_from_the_surface_to_the_centre_along_its_ray():
    # The camera sees the toy's near surface: the filter moves the point 4 cm (the
    # default offset) away from the sensor along the line of sight; a radar point, a
    # detection without the sensor's position, or a zero offset stay where they are.
    ekf = DragEkf(EkfConfig(), K)
    sensor_m, seen_m = np.array([0.0, 0.1, -0.2]), np.array([0.3, 1.3, 3.8])
    ray = (seen_m - sensor_m) / np.linalg.norm(seen_m - sensor_m)
    for sensor in (Sensor.CAMERA, Sensor.SIDE_CAMERA):
        d = Detection(0.1, tuple(seen_m), sensor, sensor_position_m=tuple(sensor_m))
        np.testing.assert_allclose(ekf._position_measurement(d),
                                   seen_m + 0.04 * ray, atol=1e-12)
    radar = Detection(0.1, tuple(seen_m), Sensor.RADAR, sensor_position_m=tuple(sensor_m))
    unplaced = Detection(0.1, tuple(seen_m), Sensor.CAMERA)
    flat = DragEkf(dataclasses.replace(EkfConfig(), camera_surface_offset_m=0.0), K)
    camera = Detection(0.1, tuple(seen_m), Sensor.CAMERA, sensor_position_m=tuple(sensor_m))
    for filter_, d in ((ekf, radar), (ekf, unplaced), (flat, camera)):
        np.testing.assert_array_equal(filter_._position_measurement(d), seen_m)


def test_the_measurement_covariance_per_sensor():
    # The detection's own covariance (5 cm without one); the radar's scaled by
    # radar_covariance_scale (4); a camera's widened by camera_centre_spread_m^2.
    config = dataclasses.replace(EkfConfig(), camera_centre_spread_m=0.02)
    ekf = DragEkf(config, K)
    stated = np.diag([1e-4, 4e-4, 9e-4])
    p = (0.0, 1.0, 3.0)
    radar = Detection(0.1, p, Sensor.RADAR, tuple(stated.ravel()))
    camera = Detection(0.1, p, Sensor.CAMERA, tuple(stated.ravel()))
    bare = Detection(0.1, p, Sensor.RADAR)
    np.testing.assert_allclose(ekf._covariance(radar), 4.0 * stated)
    np.testing.assert_allclose(ekf._covariance(camera), stated + 0.02**2 * np.eye(3))
    np.testing.assert_allclose(ekf._covariance(bare), 4.0 * 0.05**2 * np.eye(3))
    assert config.radar_covariance_scale == 4.0


def test_the_filter_ends_when_its_flight_reaches_the_plane_and_drops_points_behind_it():
    # A started filter: a point at or behind the robot (within 20 cm in front of the
    # plane) is rejected and changes nothing else; a detection after the filtered flight
    # has crossed the plane ends the filter, and nothing after it is fused.
    from drake_catch.frames import INTERCEPTION_PLANE_Z_M
    ekf = DragEkf(EkfConfig(), K)
    throw = _flight(4)
    state = FilterState()
    for d in _detections(throw, K, TIMES[:12], 0.003, np.random.default_rng(4)):
        state = ekf.step(state, d)
    assert state.x is not None and not state.over
    behind = Detection(float(TIMES[12]), (0.0, 1.0, INTERCEPTION_PLANE_Z_M + 0.19),
                       Sensor.CAMERA, tuple((1e-4 * np.eye(3)).ravel()))
    after = ekf.step(state, behind)
    assert after.rejected == state.rejected + 1 and after.used == state.used
    np.testing.assert_array_equal(after.x, state.x)
    late = Detection(3.0, (0.0, 1.0, 2.0), Sensor.CAMERA, tuple((1e-4 * np.eye(3)).ravel()))
    ended = ekf.step(after, late)
    assert ended.over and ended.used == after.used
    np.testing.assert_array_equal(ended.x, after.x)
    assert ekf.step(ended, late).used == ended.used  # over: nothing more is fused


# --- The survivors of the EKF's mutation run (issue 32) --------------------------------

def _noisy_track(seed: int = 3, std_m: float = 0.01, times=TIMES, start_s: float = 0.0):
    throw = _flight(seed)
    detections = _detections(throw, K, times, std_m, np.random.default_rng(seed))
    return Track(tuple(dataclasses.replace(d, capture_time_s=d.capture_time_s + start_s)
                       for d in detections))


def test_the_log_likelihood_is_the_joint_gaussian_of_all_the_detections():
    # Drag-free with no process noise the filter is linear in (p0, v0): the detections
    # are jointly Gaussian, Y = A z + c + e with z ~ N(x0, P0), and the sum of the
    # innovations' log densities must be log N(Y; A x0 + c, A P0 A^T + R) (prediction-
    # error decomposition), computed here in one piece by scipy.
    from scipy.stats import multivariate_normal

    config = EkfConfig(process_acceleration_psd=0.0, drag_random_walk=0.0, gate_chi2=1e9,
                       camera_surface_offset_m=0.0, camera_centre_spread_m=0.0)
    ekf = DragEkf(config, 0.0)
    rng = np.random.default_rng(5)
    throw = _flight(6, k=0.0)
    stds = rng.uniform(0.01, 0.04, len(TIMES))
    detections = tuple(
        dataclasses.replace(d, position_m=tuple(np.asarray(d.position_m) + rng.normal(0, s, 3)),
                            covariance_m2=tuple((s**2 * np.eye(3)).ravel()))
        for d, s in zip(_detections(throw, 0.0, TIMES, 0.0, rng), stds))
    result = ekf.run(Track(detections))
    x0, P0, _, t0, first = ekf._start(detections[:4])
    rows, offsets, noise = [], [], []
    for d, s in zip(detections[first:], stds[first:]):
        dt = d.capture_time_s - t0
        rows.append(np.hstack([np.eye(3), dt * np.eye(3)]))
        offsets.append(0.5 * GRAVITY_P_M_S2 * dt * dt)
        noise.append(s**2 * np.ones(3))
    A, c = np.vstack(rows), np.concatenate(offsets)
    Y = np.concatenate([d.position_m for d in detections[first:]])
    joint = multivariate_normal(A @ x0[:6] + c, A @ P0[:6, :6] @ A.T + np.diag(np.concatenate(
        noise)))
    assert result.used == len(detections) - first and result.rejected == 0
    assert result.log_likelihood == pytest.approx(joint.logpdf(Y), rel=1e-9)


def test_every_entry_point_passes_its_start_size_on():
    # init_points 6 starts from six camera detections, not the default four: run,
    # step, follow, intercept, the offline estimator and the registry's predictor must
    # all give the six-point answer.
    ekf = DragEkf(EkfConfig(), K)
    track = _noisy_track()
    six, four = ekf.run(track, 6), ekf.run(track)
    assert not np.allclose(six.x, four.x, atol=1e-9)
    state = FilterState()
    for d in track.detections:
        state = ekf.step(state, d)  # the default: four
    np.testing.assert_array_equal(state.result().x, four.x)
    followed = ekf.follow(track, FilterHistory(), 6).latest().result()
    np.testing.assert_array_equal(followed.x, six.x)
    expected = ekf.prediction(six)
    assert ekf.intercept(track, 6).point_m == expected.point_m
    assert offline_ekf(K, 6)(track).point_m == expected.point_m


def test_a_history_keeps_its_states_for_an_equal_track_and_starts_empty():
    assert FilterHistory().latest() == FilterState()
    ekf = DragEkf(EkfConfig(), K)
    track = _noisy_track()
    history = ekf.follow(track, FilterHistory())
    copy = Track(tuple(dataclasses.replace(d) for d in track.detections))
    assert copy.detections[0] is not track.detections[0]
    assert ekf.follow(copy, history) is history  # nothing filtered again


def test_the_start_covariance_is_the_line_fits_closed_form():
    # For p(t) = p0 + v0 (t - t0) over n points, (A^T A)^-1 has [0,0] = S2 / D and
    # [1,1] = n / D, D = n S2 - S1^2, with S1, S2 the sums of (t - t0) and (t - t0)^2.
    # Times start at 0.3 s, so t0 matters; the drag's prior is (0.25 k0)^2.
    ekf = DragEkf(EkfConfig(camera_centre_spread_m=0.0), K)
    track = _noisy_track(start_s=0.3)
    x, P, _, t0, first = ekf._start(track.detections[:6])
    assert first == 0 and t0 == pytest.approx(0.3)
    t = np.array([d.capture_time_s - t0 for d in track.detections[:6]])
    n, s1, s2 = len(t), t.sum(), (t * t).sum()
    determinant = n * s2 - s1 * s1
    variance = 0.01**2
    expected = np.concatenate([np.full(3, s2 / determinant * variance + 0.1**2),
                               np.full(3, n / determinant * variance + 2.0**2),
                               [(0.25 * K) ** 2]])
    np.testing.assert_allclose(np.diag(P), expected, rtol=1e-9)


def test_a_ghost_before_the_flight_is_left_out_of_the_start():
    # The first detection is 1.5 m off: the robust fit drops it and the filter starts at
    # the first inlier, its state and time there.
    ekf = DragEkf(EkfConfig(), K)
    track = _noisy_track()
    ghost = dataclasses.replace(track.detections[0],
                                position_m=tuple(np.add(track.detections[0].position_m,
                                                        (1.5, 0.0, 0.0))))
    x, _, _, t0, first = ekf._start((ghost,) + track.detections[1:10])
    assert first == 1 and t0 == track.detections[1].capture_time_s
    assert x[:3] == pytest.approx(track.detections[1].position_m, abs=0.03)


def test_the_camera_first_start_counts_camera_detections_and_skips_radar_before_them():
    # With init_points 3 the flight starts at the third camera detection; with the
    # radar's wait set to 1 it still starts from the camera alone; radar detections
    # captured before the first camera one are not fused at the start.
    track = _noisy_track(std_m=0.002)
    camera = track.detections
    ekf = DragEkf(EkfConfig(), K)
    state = FilterState()
    for d in camera[:3]:
        state = ekf.step(state, d, 3)
    assert state.x is not None and state.used == 3
    # (No surface offset: these radar points are copies of the camera's.)
    one_wait = DragEkf(EkfConfig(radar_after_camera_updates=1, camera_surface_offset_m=0.0), K)
    radar = tuple(dataclasses.replace(d, sensor=Sensor.RADAR, capture_time_s=d.capture_time_s
                                      - 0.001) for d in camera[:2])
    state = FilterState()
    for d in (radar[0], camera[0], radar[1], *camera[1:4]):
        state = one_wait.step(state, d)
    assert state.x is not None and state.camera_used == 4 and state.radar_wait == 1
    # The radar point captured after the first camera one waits for the camera's first
    # update and is then fused (used 4 camera + 1 radar); the one before it is never.
    assert state.used == 5
    # With no wait, both sensors start the flight at exactly init_points detections.
    no_wait = DragEkf(EkfConfig(radar_after_camera_updates=0), K)
    state = FilterState()
    for d in (radar[0], camera[0], radar[1], camera[1]):
        state = no_wait.step(state, d)
    assert state.x is not None and state.radar_wait == 0


def test_a_filtered_flight_that_is_not_coming_in_predicts_nothing():
    ekf = DragEkf(EkfConfig(), K)
    for vz in (0.0, 0.5):
        assert ekf.prediction(_filtered([0.0, 1.0, 3.0, 0.0, 1.0, vz, K], [0.01] * 7)) is None
    assert ekf.prediction(_filtered([0.0, 1.0, 3.0, 0.0, 1.0, -8.0, K], [0.01] * 7))


def test_a_lost_flight_restarts_from_the_run_of_rejections():
    # Twelve detections of one flight, then detections of another 1 m to the side: the
    # gate rejects them, and after restart_after_rejections (5) in a row the filter
    # restarts from those five and follows the new flight.
    ekf = DragEkf(EkfConfig(), K)
    first = _noisy_track(seed=3, std_m=0.002, times=TIMES[:12])
    other = tuple(dataclasses.replace(d, position_m=tuple(np.add(d.position_m, (1.0, 0, 0))))
                  for d in _noisy_track(seed=3, std_m=0.002).detections[12:])
    # A ghost right after the restart: the run of rejections starts afresh there, so
    # one more rejection is not a second restart.
    ghost = dataclasses.replace(other[4], capture_time_s=other[4].capture_time_s + 0.005,
                                position_m=tuple(np.add(other[4].position_m, (0.0, 1.0, 0.0))))
    result = ekf.run(Track(first.detections + other[:5] + (ghost,) + other[5:]))
    assert result.restarts == 1 and result.rejected == 6
    assert result.used == 12 + len(other)
    alone = ekf.run(Track(other[:5]))
    assert result.x[0] == pytest.approx(alone.x[0], abs=0.1)  # on the new flight
    assert np.all(np.linalg.eigvalsh(result.P) > 0)


def test_the_registrys_ekf_holds_an_uncertain_estimate_until_the_arms_deadline():
    # Never confident enough for the sigma rule (1 um), always within the deadline's
    # 10 m: the scenario's deadline policy decides, with the cell's travel time from the
    # scenario's home and the latency's upper bound.
    scenario = Scenario()
    scenario.predictor.latency.preset = "fixed"
    scenario.predictor.ekf.publish_intercept_std_m = 1e-6
    scenario.predictor.ekf.deadline_max_std_m = 10.0
    track = _noisy_track()
    asked = []

    def published(travel_s: float):
        def travel_time(start, goal, tolerance):
            asked.append((tuple(start), tolerance))
            return travel_s
        predictor = build_ekf_predictor(PredictorBuildContext(scenario, K, None, travel_time))
        return estimate_after(predictor, track, float(TIMES[-1]) + 0.02)

    assert isinstance(published(0.0), NoEstimate)  # the arm has time: wait
    assert isinstance(published(5.0), InterceptEstimate)  # it must leave now
    home = tuple(float(v) for v in scenario.robot.home_xy_m)
    assert asked and all(start == home and tolerance == scenario.predictor.ekf
                         .arrival_tolerance_m for start, tolerance in asked)


def _receding_detections() -> list[Detection]:
    """12 camera detections of a toy receding at 0.5 m/s in depth, 1 cm noise stated."""
    times = np.arange(0.0, 0.4, 1 / 30)
    covariance = tuple((0.01**2 * np.eye(3)).ravel())
    return [Detection(float(t), (0.0, 1.0 + 2.0 * t - 4.905 * t * t, 2.0 + 0.5 * t),
                      Sensor.CAMERA, covariance) for t in times]


def test_the_late_restart_starts_with_the_callers_start_size():
    ekf = DragEkf(EkfConfig(gate_chi2=1e9), K)
    detections = _receding_detections()
    state = FilterState()
    for d in detections[:8]:
        state = ekf.step(state, d, 5)
    again = FilterState(late_restart=False)
    for d in detections[:8]:
        again = ekf.step(again, d, 5)
    assert state.restarts == 1
    np.testing.assert_array_equal(state.x, again.x)


def test_the_gate_starts_after_gate_after_updates():
    # Four clean detections start the flight (four updates); a ghost 1 m off comes fifth:
    # with gate_after_updates 4 it is gated, with 5 it is fused ungated.
    track = _noisy_track(std_m=0.002)
    ghost = dataclasses.replace(track.detections[4], position_m=tuple(
        np.add(track.detections[4].position_m, (1.0, 0.0, 0.0))))
    for after, accepted in ((4, False), (5, True)):
        result = DragEkf(EkfConfig(gate_after_updates=after), K).run(
            Track(track.detections[:4] + (ghost,)))
        assert (result.used, result.rejected) == ((5, 0) if accepted else (4, 1))


def test_a_flight_that_stops_coming_in_restarts_once_from_its_recent_window():
    # A toy receding at 0.5 m/s (under 1 m/s, so the sign test matters): once the window
    # of restart_window (8) detections is full, the filter restarts from them, once, and
    # adds the restart's counts and log-likelihood to its own. A non-finite detection
    # before and one behind the plane inside the window are rejected by both.
    ekf = DragEkf(EkfConfig(gate_chi2=1e9), K)
    detections = _receding_detections()
    detections[5] = dataclasses.replace(detections[5], position_m=(0.0, 1.0, -0.5))  # behind
    nan = Detection(math.nan, (0.0, 1.0, 2.0), Sensor.CAMERA, detections[0].covariance_m2)
    state = ekf.step(FilterState(), nan)
    for d in detections[:7]:
        state = ekf.step(state, d)
    assert state.restarts == 0 and state.rejected == 2 and state.used == 6
    fused = ekf._fuse(state, detections[7])
    window = tuple(detections[:8])
    again = FilterState(late_restart=False)
    for d in window:
        again = ekf.step(again, d)
    state = ekf.step(state, detections[7])
    assert state.restarts == 1 and not state.late_restart
    assert state.used == fused.used + again.used and state.rejected == 2 + again.rejected
    assert again.rejected == 1
    assert state.log_likelihood == pytest.approx(fused.log_likelihood + again.log_likelihood,
                                                 rel=1e-12)
    for d in detections[8:]:
        state = ekf.step(state, d)
    assert state.restarts == 1  # once only


def test_a_rejection_keeps_the_prediction_and_an_acceptance_ends_the_run_of_rejections():
    # A ghost 1 m off is gated: the state is the prediction to its time (x and P). Four
    # ghosts, a good detection, four ghosts: never five in a row, so no restart.
    ekf = DragEkf(EkfConfig(), K)
    track = _noisy_track(std_m=0.002)
    state = FilterState()
    for d in track.detections[:6]:
        state = ekf.step(state, d)
    def ghost(d):
        return dataclasses.replace(d, position_m=tuple(np.add(d.position_m, (1.0, 0.0, 0.0))))
    rejected = ekf.step(state, ghost(track.detections[6]))
    x, P, _ = ekf._predict(state.x, state.P, track.detections[6].capture_time_s - state.time_s)
    assert rejected.rejected == state.rejected + 1 and rejected.used == state.used
    np.testing.assert_array_equal(rejected.x, x)
    np.testing.assert_array_equal(rejected.P, P)
    sequence = [ghost(d) for d in track.detections[6:10]] + [track.detections[10]] + [
        ghost(d) for d in track.detections[11:15]]
    for d in sequence:
        state = ekf.step(state, d)
    assert state.restarts == 0 and state.rejected == 8


def test_a_detection_with_no_capture_time_is_rejected_wherever_it_comes():
    ekf = DragEkf(EkfConfig(), K)
    track = _noisy_track()
    untimed = dataclasses.replace(track.detections[5], capture_time_s=math.nan)
    mixed = Track(track.detections[:9] + (untimed,) + track.detections[9:])
    with_it, without = ekf.run(mixed), ekf.run(track)
    assert with_it.rejected == without.rejected + 1 and with_it.used == without.used
    np.testing.assert_array_equal(with_it.x, without.x)


def test_an_identified_drag_replaces_the_nominal_one():
    assert prior_drag_per_m(EkfConfig(drag_per_m=0.05), 0.03) == 0.05
    assert prior_drag_per_m(EkfConfig(), 0.03) == 0.03


def test_the_jacobian_matches_finite_differences_below_one_metre_per_second():
    x = np.array([0.1, 1.2, 4.0, 0.2, -0.3, 0.4, 0.05])  # |v| = 0.54 m/s
    assert np.allclose(_jacobian(x), central_differences(_flow, x, 1e-7), atol=1e-8)


def test_the_predicted_covariance_is_the_flow_maps_jacobian_with_drag():
    # No process noise: P after 0.1 s is Phi P Phi^T with Phi the Jacobian of the 0.1 s
    # drag flight, here by central differences of world.aerodynamics.propagate (k as a
    # seventh state). The filter holds its Jacobian constant over each 10 ms step, which
    # is good to about 3 % here (the drag's Jacobian changes with the speed within the
    # step); a wrong first-order term or a missing step is off by far more.
    ekf = DragEkf(EkfConfig(process_acceleration_psd=0.0, drag_random_walk=0.0), K)
    x = np.array([0.1, 1.2, 5.0, 0.3, 4.0, -8.0, 3 * K])
    P = np.diag([0.02, 0.03, 0.04, 0.5, 0.6, 0.7, 1e-4]) ** 2
    _, predicted, _ = ekf._predict(x, P, 0.1)

    def flown(state):
        p, v = propagate(state[:3], state[3:6], state[6], 0.1, step_s=0.001)
        return np.concatenate([p, v, [state[6]]])

    Phi = central_differences(flown, x, 1e-6)
    expected = Phi @ P @ Phi.T
    np.testing.assert_allclose(predicted, expected, rtol=0.04, atol=1e-7)


def test_the_start_velocity_floor_is_the_configured_speed_squared():
    # 1.5 m/s (the default 2.0 squared and doubled are the same 4.0).
    ekf = DragEkf(EkfConfig(camera_centre_spread_m=0.0, initial_velocity_std_m_s=1.5), K)
    track = _noisy_track()
    _, P, _, t0, _ = ekf._start(track.detections[:6])
    t = np.array([d.capture_time_s - t0 for d in track.detections[:6]])
    n, s1, s2 = len(t), t.sum(), (t * t).sum()
    expected = n / (n * s2 - s1 * s1) * 0.01**2 + 1.5**2
    np.testing.assert_allclose(np.diag(P)[3:6], expected, rtol=1e-9)


def _doppler_case(measured_m_s: float, period_m_s: float = 0.0, std_m_s: float = 0.1):
    """A started filter's state, and a radar point at its position with this Doppler."""
    ekf = DragEkf(EkfConfig(), K)
    x = np.array([0.0, 1.0, 4.0, 0.0, 1.0, -8.0, K])
    P = np.diag([0.05, 0.05, 0.05, 0.5, 0.5, 0.5, 0.01]) ** 2
    sensor = (0.0, 0.0, -0.4)
    d = Detection(0.3, tuple(x[:3]), Sensor.RADAR, tuple((0.05**2 * np.eye(3)).ravel()),
                  sensor_position_m=sensor,
                  radial_velocity=RadialVelocity(measured_m_s, std_m_s, period_m_s))
    u = (x[:3] - sensor) / np.linalg.norm(x[:3] - sensor)
    return ekf, x, P, d, float(u @ x[3:6])


def test_an_aliased_doppler_is_unwrapped_to_the_alias_nearest_the_prediction():
    ekf, x, P, d, predicted = _doppler_case(0.0)
    truth = dataclasses.replace(d, radial_velocity=RadialVelocity(predicted + 0.1, 0.1, 0.0))
    # Aliased by a period of 0.8 m/s, twice, both ways: the same update as the truth.
    for shift in (-1.6, 1.6):
        aliased = dataclasses.replace(d, radial_velocity=RadialVelocity(
            predicted + 0.1 + shift, 0.1, 0.8))
        _, x_aliased, P_aliased, _, _ = ekf._update(x.copy(), P.copy(), aliased)
        _, x_truth, P_truth, _, _ = ekf._update(x.copy(), P.copy(), truth)
        np.testing.assert_allclose(x_aliased, x_truth, atol=1e-9)
        np.testing.assert_allclose(P_aliased, P_truth, atol=1e-12)


def test_a_doppler_far_off_the_prediction_is_gated_either_side():
    # 5 m/s off with a 0.1 m/s std: the position is fused, the Doppler is not.
    ekf, x, P, d, predicted = _doppler_case(0.0)
    no_doppler = dataclasses.replace(d, radial_velocity=None)
    _, x_position_only, P_position_only, _, _ = ekf._update(x.copy(), P.copy(), no_doppler)
    for offset in (-5.0, 5.0):
        far = dataclasses.replace(d, radial_velocity=RadialVelocity(predicted + offset, 0.1, 0.0))
        accepted, x_far, P_far, _, _ = ekf._update(x.copy(), P.copy(), far)
        assert accepted
        np.testing.assert_array_equal(x_far, x_position_only)
        np.testing.assert_array_equal(P_far, P_position_only)
    # The gate divides by the innovation's variance, measurement included: a Doppler
    # with a 1 m/s std, 5 m/s off, is still gated though its own variance exceeds the
    # prediction's along the line of sight (0.25 m^2/s^2).
    vague = dataclasses.replace(d, radial_velocity=RadialVelocity(predicted + 5.0, 1.0, 0.0))
    _, x_vague, _, _, _ = ekf._update(x.copy(), P.copy(), vague)
    np.testing.assert_array_equal(x_vague, x_position_only)
    # 0.2 m/s off (2 sigma of the measurement, less of the innovation) is fused.
    near = dataclasses.replace(d, radial_velocity=RadialVelocity(predicted + 0.2, 0.1, 0.0))
    _, x_near, _, _, _ = ekf._update(x.copy(), P.copy(), near)
    assert not np.allclose(x_near[3:6], x_position_only[3:6])


def test_the_registrys_ekf_starts_from_the_scenarios_min_points():
    scenario = Scenario()
    scenario.predictor.latency.preset = "fixed"
    scenario.predictor.min_points = 6
    track = _noisy_track()
    predictor = build_ekf_predictor(PredictorBuildContext(scenario, K, None, lambda *_: 0.0))
    estimate = estimate_after(predictor, track, float(TIMES[-1]) + 0.02)
    ekf = DragEkf(scenario.predictor.ekf, K)
    assert isinstance(estimate, InterceptEstimate)
    assert estimate.point_m == ekf.intercept(track, 6).point_m
    assert estimate.point_m != ekf.intercept(track, 4).point_m


def test_a_crossing_prior_is_the_product_of_two_gaussians_and_none_changes_nothing():
    from drake_catch.prediction.ekf import with_crossing_prior

    point, covariance = np.array([0.2, 0.5]), np.array([[0.04, 0.01], [0.01, 0.09]])
    plain = EkfConfig()
    same_point, same_covariance = with_crossing_prior(point, covariance, plain)
    np.testing.assert_array_equal(same_point, point)
    np.testing.assert_array_equal(same_covariance, covariance)
    config = dataclasses.replace(plain, crossing_prior_mean_xy_m=[0.0, 0.3],
                     crossing_prior_std_xy_m=[0.1, 0.1])
    mean, combined = with_crossing_prior(point, covariance, config)
    # Against the covariance form: K = S0 (S0 + C)^-1, mean = m0 + K (point - m0).
    prior_cov = np.diag([0.01, 0.01])
    gain = prior_cov @ np.linalg.inv(prior_cov + covariance)
    np.testing.assert_allclose(mean, [0.0, 0.3] + gain @ (point - [0.0, 0.3]), atol=1e-12)
    np.testing.assert_allclose(combined, prior_cov - gain @ prior_cov, atol=1e-12)
    # Sharper than either; an estimate far sharper than the prior keeps its point.
    assert np.all(np.diag(combined) < np.minimum(np.diag(covariance), 0.01))
    sharp, _ = with_crossing_prior(point, 1e-8 * np.eye(2), config)
    np.testing.assert_allclose(sharp, point, atol=1e-5)
    # A crossing of unknown covariance is left alone.
    unknown = np.full((2, 2), np.inf)
    assert with_crossing_prior(point, unknown, config)[1] is unknown


def test_the_filters_prediction_carries_the_prior_it_is_given():
    x = [0.05, 1.6, 3.2, 0.1, 1.5, -7.5, K]
    result = _filtered(x, [0.02, 0.03, 0.04, 0.08, 0.12, 0.15, 0.1 * K])
    plain = DragEkf(EkfConfig(), K).prediction(result)
    config = dataclasses.replace(EkfConfig(), crossing_prior_mean_xy_m=[0.0, 0.3],
                     crossing_prior_std_xy_m=[0.05, 0.05])
    informed = DragEkf(config, K).prediction(result)
    assert informed.std_m < plain.std_m
    assert informed.arrival_time_s == plain.arrival_time_s
    # Pulled toward the prior's mean on both axes.
    assert abs(informed.point_m[0] - 0.0) < abs(plain.point_m[0] - 0.0)
    assert abs(informed.point_m[1] - 0.3) < abs(plain.point_m[1] - 0.3)


def _biased_track(seed: int, bias: np.ndarray, camera_m: np.ndarray, std_m: float):
    """Camera detections of one flight through a believed pose off by `bias` =
    [rotation about the camera (3, rad), translation (3, m)], with white noise."""
    from pydrake.math import RollPitchYaw

    rng = np.random.default_rng(seed)
    throw = _flight(seed)
    rotation = RollPitchYaw(bias[:3]).ToRotationMatrix().matrix()
    covariance = tuple((std_m**2 * np.eye(3)).ravel())
    detections = []
    for t in TIMES:
        p, _ = propagate(throw.position_m, throw.velocity_m_s, K, float(t))
        seen = camera_m + rotation @ (p - camera_m) + bias[3:] + rng.normal(0.0, std_m, 3)
        detections.append(Detection(float(t), tuple(map(float, seen)), Sensor.CAMERA,
                                    covariance, sensor_position_m=tuple(camera_m)))
    return throw, Track(tuple(detections))


def test_the_bias_jacobian_is_the_small_rigid_error_of_the_pose():
    from pydrake.math import RollPitchYaw

    from drake_catch.prediction.ekf import camera_bias_jacobian

    camera, point = np.array([0.1, 0.4, 0.2]), np.array([0.5, 1.0, -5.0])
    b = np.array([2e-4, -3e-4, 1e-4, 0.002, -0.001, 0.003])
    R = RollPitchYaw(b[:3]).ToRotationMatrix().matrix()
    moved = camera + R @ (point - camera) + b[3:]
    np.testing.assert_allclose(camera_bias_jacobian(point, camera) @ b, moved - point,
                               atol=1e-6)


def test_considering_the_cameras_bias_makes_the_state_covariance_honest():
    # 120 flights, each seen through its own pose error drawn from the considered prior
    # (0.7 deg, 1.2 cm per axis). The final state's NEES (6 dof), against the plain
    # filter's own on the same flights seen without any pose error (its process noise
    # and start floors make it a little cautious: 3.3 here): considering the bias
    # keeps the filter that honest (4.1); treating the bias as white noise believes the
    # state far too much (149).
    std_rad, std_m = math.radians(0.7), 0.012
    plain = EkfConfig(camera_surface_offset_m=0.0, gate_chi2=1e9)
    considered = dataclasses.replace(plain, camera_bias_rotation_std_deg=0.7,
                                     camera_bias_translation_std_m=std_m)
    camera = np.array([0.0, 0.3, 0.1])
    nees = {"baseline": [], "plain": [], "considered": []}
    rng = np.random.default_rng(11)
    for seed in range(120):
        bias = np.concatenate([rng.normal(0, std_rad, 3), rng.normal(0, std_m, 3)])
        for name, config, seen in (("baseline", plain, 0.0 * bias), ("plain", plain, bias),
                                   ("considered", considered, bias)):
            throw, track = _biased_track(seed, seen, camera, 0.01)
            result = DragEkf(config, K).run(track)
            p, v = propagate(throw.position_m, throw.velocity_m_s, K, result.time_s)
            error = result.x[:6] - np.concatenate([p, v])
            nees[name].append(float(error @ np.linalg.solve(result.P[:6, :6], error)))
    mean = {name: float(np.mean(values)) for name, values in nees.items()}
    assert 0.8 < mean["considered"] / mean["baseline"] < 2.0, mean
    assert mean["plain"] > 10 * mean["considered"], mean


def test_without_a_considered_bias_the_filter_is_the_plain_one():
    # The consider path off: the same numbers, bit for bit, as before it existed.
    camera = np.array([0.0, 0.3, 0.1])
    _, track = _biased_track(3, np.zeros(6), camera, 0.01)
    result = DragEkf(EkfConfig(), K).run(track)
    state = FilterState()
    for d in track.detections:
        state = DragEkf(EkfConfig(), K).step(state, d)
    assert state.C is None
    assert np.array_equal(state.x, result.x) and np.array_equal(state.P, result.P)
