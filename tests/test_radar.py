"""The IWR1443 radar model and the paper's radar filter."""

import math

import numpy as np
import pytest
from pydrake.math import RigidTransform

from drake_catch.contracts import Detection, NoDetection, RadarFrame, RadarPoint, Sensor
from drake_catch.perception.radar_filter import RadarFilter, select_target
from drake_catch.scenario import RadarConfig
from drake_catch.sensors.radar import quantise, wrap_velocity

CONFIG = RadarConfig()


def test_velocity_wraps_beyond_the_chirps_maximum():
    assert wrap_velocity(-5.0, 8.1) == pytest.approx(-5.0)
    assert wrap_velocity(-9.0, 8.1) == pytest.approx(7.2)  # a fast throw aliases
    assert wrap_velocity(8.1, 8.1) == pytest.approx(-8.1)
    assert quantise(1.3, 0.51) == pytest.approx(1.53)
    assert quantise(-0.2, 0.51) == 0.0


def test_filter_drops_static_and_receding_and_keeps_the_fastest():
    frame = RadarFrame(0.2, 6, (
        RadarPoint(0.0, 3.0, 0.0, 0.0, 20.0),     # static
        RadarPoint(0.1, 2.0, 0.1, 1.53, 20.0),    # moving away
        RadarPoint(0.0, 4.0, 0.5, -2.04, 15.0),
        RadarPoint(0.0, 5.0, 0.6, -6.12, 12.0),   # the fastest approaching
    ))
    assert select_target(frame, CONFIG).radial_velocity_m_s == pytest.approx(-6.12)
    detection = RadarFilter(CONFIG, RigidTransform()).locate(frame)
    assert isinstance(detection, Detection) and detection.capture_time_s == 0.2
    assert detection.position_m == pytest.approx((0.0, 5.0, 0.6))
    covariance = np.array(detection.covariance_m2).reshape(3, 3)
    # Along the line of sight the range noise; across it, r times the angle noise.
    assert np.allclose(covariance, covariance.T)
    assert np.sqrt(np.linalg.eigvalsh(covariance)).max() == pytest.approx(
        math.hypot(5.0, 0.6) * math.radians(CONFIG.elevation_noise_deg), rel=0.01)


@pytest.mark.parametrize("points", [
    (),
    (RadarPoint(0.0, 3.0, 0.0, 0.0, 20.0),),
    (RadarPoint(math.nan, 3.0, 0.0, -3.0, 20.0), RadarPoint(0.0, 2.0, 0.0, math.nan, 9.0)),
])
def test_empty_static_or_nan_frames_give_no_detection(points):
    result = RadarFilter(CONFIG, RigidTransform()).locate(RadarFrame(0.5, 15, points))
    assert isinstance(result, NoDetection) and result.capture_time_s == 0.5


@pytest.mark.slow  # the session's 121 s of recorded sensor throws
def test_filter_picks_piglet_in_99_percent_of_frames_where_it_was_detected(ekf_runs):
    _, runs = ekf_runs
    detected = picked = 0
    for _, _, frames, picks, _ in runs:
        for frame, pick in zip(frames, picks):
            piglet = [p for p in frame.points if p.source == "piglet"]
            if not piglet:
                continue
            detected += 1
            target = select_target(frame, CONFIG)
            picked += target is not None and target.source == "piglet"
            assert isinstance(pick, Detection) or target is None
    # Measured on the session's 20 throws: Piglet picked in 395 of the 396 frames where
    # the radar detected it.
    assert detected >= 0.75 * 396
    assert picked / detected >= 0.99, (picked, detected)


@pytest.mark.slow  # the session's 121 s of recorded sensor throws
def test_clutter_is_static_and_the_thrower_appears(ekf_runs):
    _, runs = ekf_runs
    sources = {}
    for _, _, frames, _, _ in runs:
        for frame in frames:
            for p in frame.points:
                sources.setdefault(p.source, []).append(p.radial_velocity_m_s)
    assert set(sources) >= {"piglet", "thrower", "clutter", "ghost"}
    assert all(v == 0.0 for v in sources["clutter"])
    # The arm moves toward the radar at release and away when pulled back.
    assert min(sources["thrower"]) < -2.0 and max(sources["thrower"]) > 1.0
    assert max(abs(v) for v in sources["piglet"]) <= CONFIG.max_velocity_m_s


def _believed_pose() -> RigidTransform:
    from pydrake.math import RollPitchYaw

    return RigidTransform(RollPitchYaw(np.radians([-88.0, 3.0, 178.0])), [0.05, -0.12, 0.02])


def test_the_filter_system_reports_the_fastest_point_through_the_believed_pose():
    # Through the LeafSystem's ports: the point in the paper frame is X_PR p_R (Drake's
    # transform against the same rotation written out by hand), the sensor's position
    # the pose's translation, the Doppler's spread the noise and the bin's uniform error.
    from pydrake.systems.analysis import Simulator


    X_PR = _believed_pose()
    radar_filter = RadarFilter(CONFIG, X_PR)
    context = Simulator(radar_filter).get_mutable_context()
    p_R = np.array([0.4, 4.2, 0.35])
    frame = RadarFrame(0.25, 7, (RadarPoint(*p_R, -5.61, 14.0),
                                 RadarPoint(0.0, 3.0, 0.0, -0.2, 25.0)))  # within half a bin
    radar_filter.GetInputPort("radar_frame").FixValue(context, frame)
    detection = radar_filter.GetOutputPort("detection").Eval(context)
    R, p = X_PR.rotation().matrix(), X_PR.translation()
    assert detection.sensor is Sensor.RADAR and detection.capture_time_s == 0.25
    np.testing.assert_allclose(detection.position_m, R @ p_R + p, atol=1e-12)
    np.testing.assert_allclose(detection.sensor_position_m, p, atol=1e-15)
    doppler = detection.radial_velocity
    assert doppler.value_m_s == -5.61 and doppler.period_m_s == 2 * CONFIG.max_velocity_m_s
    assert doppler.std_m_s == pytest.approx(math.sqrt(
        CONFIG.velocity_noise_m_s ** 2 + CONFIG.velocity_resolution_m_s ** 2 / 12))
    # Only the static point: no moving target.
    radar_filter.GetInputPort("radar_frame").FixValue(
        context, RadarFrame(0.3, 8, frame.points[1:]))
    assert isinstance(radar_filter.GetOutputPort("detection").Eval(context), NoDetection)


def _radar_model_samples(r, azimuth, elevation, n, rng) -> np.ndarray:
    """Points as the radar model draws them (sensors.radar: range, azimuth in the
    horizontal plane, elevation from it), in the radar frame."""
    rs = r + rng.normal(0.0, CONFIG.range_noise_m, n)
    az = azimuth + np.radians(rng.normal(0.0, CONFIG.azimuth_noise_deg, n))
    el = elevation + np.radians(rng.normal(0.0, CONFIG.elevation_noise_deg, n))
    return rs[:, None] * np.column_stack([np.cos(el) * np.sin(az), np.cos(el) * np.cos(az),
                                          np.sin(el)])


def _stated_covariance(p_R) -> np.ndarray:
    X_PR = _believed_pose()
    detection = RadarFilter(CONFIG, X_PR).locate(RadarFrame(0.0, 0, (
        RadarPoint(*p_R, -4.08, 14.0),)))
    return np.array(detection.covariance_m2).reshape(3, 3)


R_AT, AZIMUTH_AT, ELEVATION_AT = 4.5, math.radians(8.0), math.radians(5.0)


def test_the_filters_covariance_is_the_radar_models_noise_to_first_order():
    # The Jacobian of the model's spherical-to-Cartesian map, written out here: columns
    # d p / d(range, azimuth, elevation). The filter takes r (not r cos(elevation)) for
    # the azimuth's lever, 0.4 % more at 5 deg; rotated into the paper frame, the stated
    # covariance must match J diag(sigma^2) J^T along every direction.
    r, az, el = R_AT, AZIMUTH_AT, ELEVATION_AT
    ca, sa, ce, se = math.cos(az), math.sin(az), math.cos(el), math.sin(el)
    J = np.column_stack([[ce * sa, ce * ca, se], [r * ce * ca, -r * ce * sa, 0.0],
                         [-r * se * sa, -r * se * ca, r * ce]])
    sigmas = np.array([CONFIG.range_noise_m, math.radians(CONFIG.azimuth_noise_deg),
                       math.radians(CONFIG.elevation_noise_deg)])
    R = _believed_pose().rotation().matrix()
    expected_P = R @ J @ np.diag(sigmas ** 2) @ J.T @ R.T
    stated_P = _stated_covariance(r * J[:, 0])
    for direction in (*np.eye(3), *np.linalg.eigh(expected_P)[1].T):
        assert math.sqrt(direction @ stated_P @ direction) == pytest.approx(
            math.sqrt(direction @ expected_P @ direction), rel=0.01), direction


def test_to_second_order_the_elevation_noise_also_spreads_the_range():
    # A known limit of the filter's first-order covariance (what the EKF is told): the
    # IWR1443's 6 deg of elevation noise bends the points along an arc, r (1 - cos d),
    # which the Monte Carlo of the model's own noise shows along the line of sight.
    rng = np.random.default_rng(3)
    samples = _radar_model_samples(R_AT, AZIMUTH_AT, ELEVATION_AT, 40000, rng)
    p_R = R_AT * np.array([
        math.cos(ELEVATION_AT) * math.sin(AZIMUTH_AT),
        math.cos(ELEVATION_AT) * math.cos(AZIMUTH_AT), math.sin(ELEVATION_AT)])
    line_of_sight = p_R / np.linalg.norm(p_R)
    sampled = float(np.std(samples @ line_of_sight))
    # Measured: 4.5 cm along the line of sight, where the filter states the 3.0 cm range
    # noise alone (r d^2 / sqrt 2 = 3.5 cm from the arc, added in quadrature).
    assert CONFIG.range_noise_m == 0.03
    assert 0.75 * 0.045 < sampled < 1.25 * 0.045


def test_the_filters_stated_axes_are_the_range_and_r_times_each_angle():
    # The filter's model at any elevation (here 40 deg, and straight up): orthogonal axes
    # along the line of sight (range noise), horizontal across it (r x azimuth noise) and
    # the third (r x elevation noise).
    X_PR = _believed_pose()
    R = X_PR.rotation().matrix()
    for p_R in (np.array([0.9, 2.6, 2.3]), np.array([0.0, 0.0, 3.0])):
        r = float(np.linalg.norm(p_R))
        covariance = R.T @ _stated_covariance(p_R) @ R  # back in the radar frame
        assert np.all(np.isfinite(covariance))
        u = p_R / r
        assert u @ covariance @ u == pytest.approx(CONFIG.range_noise_m ** 2, rel=1e-9)
        expected = sorted([CONFIG.range_noise_m, r * math.radians(CONFIG.azimuth_noise_deg),
                           r * math.radians(CONFIG.elevation_noise_deg)])
        if abs(u[2]) < 1.0:  # straight up, azimuth is undefined: only the range is checked
            np.testing.assert_allclose(np.sqrt(np.linalg.eigvalsh(covariance)), expected,
                                       rtol=1e-9)


def test_the_first_finite_approaching_point_wins_and_bins_count_from_one():
    # A NaN point does not end the search; one velocity bin toward the radar (-0.51 m/s,
    # the slowest quantised approach) is a moving target; of two equally fast points the
    # first listed is kept. (Half a bin exactly never occurs: readings are quantised.)
    res = CONFIG.velocity_resolution_m_s
    nan_first = RadarFrame(0.1, 1, (RadarPoint(math.nan, 3.0, 0.0, -3.0, 20.0),
                                    RadarPoint(0.0, 4.0, 0.2, -res, 12.0)))
    assert select_target(nan_first, CONFIG) == nan_first.points[1]
    tie = RadarFrame(0.1, 2, (RadarPoint(0.0, 4.0, 0.2, -2 * res, 12.0, "first"),
                              RadarPoint(0.1, 3.0, 0.2, -2 * res, 12.0, "second")))
    assert select_target(tie, CONFIG).source == "first"
    result = RadarFilter(CONFIG, RigidTransform()).locate(RadarFrame(0.4, 3, ()))
    assert (result.sensor, result.reason) == (Sensor.RADAR, "no moving target")
