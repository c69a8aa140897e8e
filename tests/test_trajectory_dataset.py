"""`drake-catch dataset trajectories`: tracks of simulated throws and their true crossings."""

import numpy as np
import pytest

from drake_catch.commands import main
from drake_catch.frames import GRAVITY_M_S2, INTERCEPTION_PLANE_Z_M
from drake_catch.learning.shards import load_split, read_manifest
from drake_catch.learning.watched_flight import watched_sampler
from drake_catch.scenario import Scenario
from drake_catch.world.aerodynamics import drag_constant_per_m, propagate_to_plane
from tests.independent_flight import euler_crossing

pytestmark = pytest.mark.slow  # minutes of simulation: CI's slow stage


@pytest.fixture(scope="module")
def throws(tmp_path_factory):
    folder = tmp_path_factory.mktemp("trajectories")
    assert main(["dataset", "trajectories", "--out", str(folder), "--throws", "3",
                 "--seed", "5", "--shard-size", "1", "--quiet"]) == 0
    return folder


def test_manifest_split_and_shapes(throws):
    manifest = read_manifest(throws)
    assert manifest["complete"] and manifest["splits"] == {"train": 1, "validation": 1,
                                                           "test": 1}
    train = load_split(throws, "train", "trajectories")
    assert train["points"].shape == (1, 256, 5) and train["intercept_xy_m"].shape == (1, 2)


def test_true_crossing_matches_an_independent_integration(throws):
    k = drag_constant_per_m(Scenario().aerodynamics, 0.15)
    for split in ("train", "validation", "test"):
        data = load_split(throws, split, "trajectories")
        for state, xy, arrival in zip(data["release_state"], data["intercept_xy_m"],
                                      data["arrival_time_s"]):
            p, t = euler_crossing(state, k)
            np.testing.assert_allclose(xy, p[:2], atol=2e-3)
            assert arrival == pytest.approx(t, abs=1e-3)


def test_track_points_lie_on_the_flight_at_their_capture_times(throws):
    k = drag_constant_per_m(Scenario().aerodynamics, 0.15)
    for split in ("train", "validation", "test"):
        data = load_split(throws, split, "trajectories")
        for points, n, state, arrival in zip(data["points"], data["length"],
                                             data["release_state"], data["arrival_time_s"]):
            track = points[:n]
            assert n >= 10 and np.all(np.diff(track[:, 0]) >= 0)
            assert set(np.unique(track[:, 4])) == {0.0, 1.0}  # both sensors
            in_flight = track[track[:, 0] < arrival - 0.05]
            errors = []
            for t, x, y, z, _ in in_flight:
                # Integrate the release state to the capture time.
                p, v, s = np.array(state[:3]), np.array(state[3:]), 0.0
                while s < t:
                    h = min(1e-4, t - s)
                    v = v + h * (-k * np.linalg.norm(v) * v - np.array([0, GRAVITY_M_S2, 0]))
                    p, s = p + h * v, s + h
                errors.append(np.linalg.norm(p - [x, y, z]))
            # Sensor noise, calibration errors, the toy's size and radar ghosts: the
            # median point is within 15 cm of where Piglet really was.
            assert np.median(errors) < 0.15


def test_a_tumbling_bottles_label_is_the_crossing_of_its_simulated_flight():
    # The sampler's simulations log the bottle's centre of mass (its link frame) at every
    # step, read from the plant (drake_catch.learning.watched_flight).
    sampler, path = watched_sampler("bottle", seed=5, localizer="colour")
    cell, throws = sampler.cell, []
    sample_throw = cell.sample_throw
    cell.sample_throw = lambda *args: throws.append(sample_throw(*args)) or throws[-1]
    sample = sampler.sample(0)
    a = np.array(path)
    z = a[:, 3] - INTERCEPTION_PLANE_Z_M
    i = np.nonzero((z[:-1] > 0) & (z[1:] <= 0))[0][0]
    w = (a[i, 3] - INTERCEPTION_PLANE_Z_M) / (a[i, 3] - a[i + 1, 3])
    np.testing.assert_allclose(sample["intercept_xy_m"], (1 - w) * a[i, 1:3] + w * a[i + 1, 1:3],
                               atol=1e-6)
    assert sample["arrival_time_s"] == pytest.approx((1 - w) * a[i, 0] + w * a[i + 1, 0], abs=1e-6)
    # Its attitude-averaged point-mass flight, which the thrower aims with, crosses 9.5 cm
    # away: a label from that would teach a predictor the wrong point.
    point_mass = propagate_to_plane(throws[0].position_m, throws[0].velocity_m_s,
                                    cell.drag_constant_per_m, INTERCEPTION_PLANE_Z_M)
    assert np.linalg.norm(point_mass.position_m[:2] - sample["intercept_xy_m"]) > 0.05
