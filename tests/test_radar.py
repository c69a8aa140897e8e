"""The IWR1443 radar model and the paper's radar filter."""

import math

import numpy as np
import pytest
from pydrake.math import RigidTransform

from drake_catch.contracts import Detection, NoDetection, RadarFrame, RadarPoint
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
