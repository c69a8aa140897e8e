"""The predictor's samples: ten-point windows, prefixes before the crossing, X/Y shifts."""

import numpy as np

from drake_catch.contracts import Detection, Sensor, Track
from drake_catch.learning.trajectory_data import (
    add_camera_noise,
    augment_with_shifts,
    prefix_samples,
)
from drake_catch.networks.track_features import (
    FEATURES,
    WINDOW,
    array_to_track,
    track_to_array,
    window_features,
)


def _points(n, t0=0.1, dt=1 / 30):
    t = t0 + dt * np.arange(n)
    return np.column_stack([t, 0.01 * t, 1.5 - t, 6.0 - 8.0 * t, np.arange(n) % 2])


def test_track_array_round_trip_keeps_sensor_flags():
    track = Track((Detection(0.1, (1.0, 2.0, 3.0), Sensor.CAMERA),
                   Detection(0.12, (1.1, 2.1, 2.9), Sensor.RADAR)))
    points = track_to_array(track)
    np.testing.assert_allclose(points, [[0.1, 1, 2, 3, 1], [0.12, 1.1, 2.1, 2.9, 0]])
    assert array_to_track(points) == track


def test_short_window_is_zero_padded_at_the_front_with_times_from_its_first_point():
    points = _points(4)
    window = window_features(points)
    assert window.shape == (WINDOW, FEATURES)
    assert not window[:6].any()
    np.testing.assert_allclose(window[6:, :3], points[:, 1:4], rtol=1e-6)
    np.testing.assert_allclose(window[6:, 3], points[:, 0] - points[0, 0], atol=1e-7)
    np.testing.assert_array_equal(window[6:, 4], points[:, 4])


def test_long_window_keeps_the_last_ten_points():
    points = _points(25)
    window = window_features(points)
    np.testing.assert_allclose(window[:, :3], points[-10:, 1:4], rtol=1e-6)
    assert window[0, 3] == 0.0 and np.isclose(window[-1, 3], 9 / 30)


def test_prefixes_stop_before_the_crossing():
    n = 30
    points = np.zeros((1, 64, 5))
    points[0, :n] = _points(n)
    arrival = points[0, 19, 0] + 1e-3  # the crossing just after the 20th point
    samples = prefix_samples(points, np.array([n]), np.array([[0.1, 0.2]]),
                             np.array([arrival]), min_points=4)
    assert samples.prefix_length.tolist() == list(range(4, 21))
    assert (samples.lead_time_s > 0).all()
    np.testing.assert_allclose(samples.targets, [[0.1, 0.2]] * 17)


def test_shifted_copies_move_points_and_target_together_and_leave_padding():
    points = np.zeros((2, 16, 5))
    points[0, :5], points[1, :8] = _points(5), _points(8)
    lengths = np.array([5, 8])
    xy = np.array([[0.0, 0.3], [0.1, 0.2]])
    out_points, out_lengths, out_xy, out_arrival = augment_with_shifts(
        points, lengths, xy, np.array([1.0, 1.1]), copies=5, shift_std_m=(0.1, 0.1), seed=0)
    assert len(out_points) == 10 and out_lengths.tolist() == [5, 8] * 5
    np.testing.assert_array_equal(out_points[:2], points)  # the originals come first
    for k in range(2, 10):
        i = k % 2
        shift = out_xy[k] - xy[i]
        assert np.abs(shift).max() > 0
        n = lengths[i]
        np.testing.assert_allclose(out_points[k, :n, 1:3] - points[i, :n, 1:3],
                                   np.tile(shift, (n, 1)))
        np.testing.assert_array_equal(out_points[k, :n, [0, 3, 4]], points[i, :n, [0, 3, 4]])
        assert not out_points[k, n:].any()
    np.testing.assert_array_equal(out_arrival, [1.0, 1.1] * 5)


def test_camera_noise_moves_only_camera_points_of_every_second_track():
    points = np.zeros((4, 16, 5))
    for i in range(4):
        points[i, :12] = _points(12)
    lengths = np.full(4, 12)
    covariance = np.diag([0.01, 0.02, 0.09])
    noisy = add_camera_noise(points, lengths, covariance, every=2, seed=0)
    np.testing.assert_array_equal(noisy[[1, 3]], points[[1, 3]])
    camera = points[0, :12, 4] > 0.5
    for i in (0, 2):
        np.testing.assert_array_equal(noisy[i, :12][~camera], points[i, :12][~camera])
        assert np.abs(noisy[i, :12][camera, 1:4] - points[i, :12][camera, 1:4]).min() > 0
        np.testing.assert_array_equal(noisy[i, :, [0, 4]], points[i, :, [0, 4]])
        assert not noisy[i, 12:].any()
    # Over many tracks the added error has the given covariance.
    many = np.zeros((4000, 2, 5))
    many[:, :, 4] = 1.0
    errors = add_camera_noise(many, np.full(4000, 2), covariance, every=1, seed=1)[:, 0, 1:4]
    np.testing.assert_allclose(np.cov(errors.T), covariance, atol=0.006)
