"""Identifying the toy's flight model from tracks, on flights integrated another way."""

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.stats import multivariate_normal

from drake_catch.contracts import Detection, Sensor, Track
from drake_catch.lab.flight_identification import (
    fit_throw_drag,
    identify_flight,
    innovation_log_likelihood,
    on_grid_edge,
    pool_random_effects,
)
from drake_catch.prediction.ekf import DragEkf
from drake_catch.scenario import EkfConfig
from tests.cli_runner import assert_one_line_error, run_cli

G = 9.81
CAMERA_AT = (0.0, 0.0, 0.0)
NO_OFFSET = EkfConfig(camera_surface_offset_m=0.0)


def _flight(k: float, rng, process_psd: float = 0.0, duration_s: float = 0.8):
    """A 6.7 m lob toward the robot: scipy's adaptive RK45 (or Euler-Maruyama at 1 ms
    with white-noise acceleration), positions at the camera's 30 Hz."""
    p0 = np.array([rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.0), 5.5])
    v0 = np.array([rng.uniform(-0.3, 0.3), rng.uniform(5.0, 6.0), -rng.uniform(7.5, 8.5)])
    times = np.arange(0.15, duration_s, 1 / 30)
    if process_psd == 0.0:
        def flow(_, s):
            v = s[3:]
            return np.concatenate([v, [0.0, -G, 0.0] - k * np.linalg.norm(v) * v])
        solution = solve_ivp(flow, (0.0, times[-1]), np.concatenate([p0, v0]), t_eval=times,
                             rtol=1e-10, atol=1e-12)
        return times, solution.y[:3].T
    h = 0.001
    p, v, out, t = p0.copy(), v0.copy(), [], 0.0
    for target in times:
        while t < target - 1e-12:
            a = np.array([0.0, -G, 0.0]) - k * np.linalg.norm(v) * v
            v = v + a * h + rng.normal(0.0, process_psd * math.sqrt(h), 3)
            p = p + v * h
            t += h
        out.append(p.copy())
    return times, np.array(out)


def _track(times, positions, std_m: float, rng) -> Track:
    covariance = tuple((std_m**2 * np.eye(3)).ravel())
    return Track(tuple(
        Detection(float(t), tuple(map(float, p + rng.normal(0.0, std_m, 3))), Sensor.CAMERA,
                  covariance, sensor_position_m=CAMERA_AT)
        for t, p in zip(times, positions)))


def test_a_throws_fit_recovers_the_drag_of_an_independent_integration():
    rng = np.random.default_rng(3)
    fits = [fit_throw_drag(_track(*_flight(0.05, rng), 0.01, rng), 0.0, 0.06)
            for _ in range(8)]
    for fit in fits:
        assert abs(fit.drag_per_m - 0.05) < 4 * fit.standard_error_per_m + 1e-3
        # The whitened residual is about one sigma when the covariances are right.
        assert 0.6 < fit.rms_residual_sigma < 1.4
    pulls = [(f.drag_per_m - 0.05) / f.standard_error_per_m for f in fits]
    assert np.std(pulls) < 2.0  # the standard error is about right, not 10x too small


def test_a_track_too_short_to_fit_gives_none():
    rng = np.random.default_rng(4)
    times, positions = _flight(0.05, rng)
    assert fit_throw_drag(_track(times[:5], positions[:5], 0.01, rng), 0.0, 0.05) is None


def test_random_effects_pooling_matches_the_dersimonian_laird_formulas():
    # Consistent estimates: no spread between them; the mean is the weighted mean.
    pooled = pool_random_effects([1.0, 2.0, 3.0], [1.0, 1.0, 1.0])
    assert pooled.between_throws_std_per_m == 0.0
    assert pooled.drag_per_m == pytest.approx(2.0)
    assert pooled.standard_error_per_m == pytest.approx(1 / math.sqrt(3))
    # Two estimates 10 sigma apart: Q = 50, tau^2 = (50 - 1) / (2 - 1) = 49.
    pooled = pool_random_effects([0.0, 10.0], [1.0, 1.0])
    assert pooled.between_throws_std_per_m == pytest.approx(7.0)
    assert pooled.drag_per_m == pytest.approx(5.0)
    assert pooled.standard_error_per_m == pytest.approx(1 / math.sqrt(2 / 50))
    with pytest.raises(ValueError):
        pool_random_effects([], [])


def test_the_position_innovation_log_likelihood_is_the_gaussian_density():
    ekf = DragEkf(NO_OFFSET, 0.05)
    x = np.array([0.0, 1.0, 3.0, 0.1, 2.0, -7.0, 0.05])
    P = np.diag([0.02, 0.03, 0.05, 0.5, 0.5, 0.5, 1e-4]) ** 2
    d = Detection(0.0, (0.01, 1.02, 2.96), Sensor.CAMERA, tuple((0.01**2 * np.eye(3)).ravel()),
                  sensor_position_m=CAMERA_AT)
    accepted, _, _, _, log_likelihood = ekf._update(x.copy(), P.copy(), d)
    expected = multivariate_normal(mean=x[:3], cov=P[:3, :3] + 0.01**2 * np.eye(3)).logpdf(
        d.position_m)
    assert accepted and log_likelihood == pytest.approx(expected, rel=1e-9)


def test_the_likelihood_prefers_the_true_drag_and_the_flights_process_noise():
    rng = np.random.default_rng(5)
    calm = [_track(*_flight(0.05, rng), 0.01, rng) for _ in range(6)]
    config = dataclasses.replace(NO_OFFSET, drag_prior_relative_std=0.02, drag_random_walk=0.0,
                                 process_acceleration_psd=0.03)

    def likelihood(tracks, **changes):
        return innovation_log_likelihood(tracks, dataclasses.replace(config, **changes), 0.05)

    assert likelihood(calm, drag_per_m=0.05) > likelihood(calm, drag_per_m=0.075)
    assert likelihood(calm, process_acceleration_psd=0.03) > likelihood(
        calm, process_acceleration_psd=1.0)
    gusty = [_track(*_flight(0.05, rng, process_psd=3.0), 0.01, rng) for _ in range(6)]
    assert likelihood(gusty, process_acceleration_psd=3.0) > likelihood(
        gusty, process_acceleration_psd=0.03)


def test_identify_flight_measures_an_unknown_drag_and_sets_the_filter_to_it():
    rng = np.random.default_rng(6)
    tracks = [_track(*_flight(0.045, rng), 0.01, rng) for _ in range(10)]
    # The filter believes the nominal 0.06; the toy's is 0.045.
    result = identify_flight(tracks, NO_OFFSET, 0.06, process_acceleration_grid=(0.03, 1.0),
                             drag_random_walk_grid=(0.0, 0.01), drag_prior_grid=(0.02, 0.25))
    assert result.drag.drag_per_m == pytest.approx(0.045, rel=0.05)
    assert result.drag.throws == 10
    assert (result.process_acceleration_psd, result.drag_random_walk) == (0.03, 0.0)
    configured = result.apply(NO_OFFSET)
    assert configured.drag_per_m == result.drag.drag_per_m
    assert configured.drag_prior_relative_std == result.drag_prior_relative_std
    # The filter starts from the identified k, not the nominal one it is given.
    state = DragEkf(configured, 0.06).run(tracks[0])
    assert state.x[6] == pytest.approx(result.drag.drag_per_m, rel=0.1)
    with pytest.raises(ValueError, match="none of the 1 tracks"):
        identify_flight([Track()], NO_OFFSET, 0.06)


def test_a_noisy_flight_picks_the_grids_top_acceleration_and_says_so():
    rng = np.random.default_rng(8)
    gusty = [_track(*_flight(0.05, rng, process_psd=3.0), 0.01, rng) for _ in range(6)]
    narrow = identify_flight(gusty, NO_OFFSET, 0.05, process_acceleration_grid=(0.03, 0.3),
                             drag_random_walk_grid=(0.0, 0.01), drag_prior_grid=(0.02,))
    assert narrow.process_acceleration_psd == 0.3
    assert "process_acceleration_psd" in on_grid_edge(narrow)
    wider = identify_flight(gusty, NO_OFFSET, 0.05, process_acceleration_grid=(0.3, 3.0, 30.0),
                            drag_random_walk_grid=(0.0, 0.01), drag_prior_grid=(0.02,))
    # The flight's own 3.0, inside the grid; a random walk of 0 is the end of what is
    # possible, not of the grid, and a one-value grid has no edge to report.
    assert (wider.process_acceleration_psd, wider.drag_random_walk) == (3.0, 0.0)
    assert on_grid_edge(wider) == []


@pytest.mark.parametrize("arguments, message", [
    (["--throws", "2"], "--throws: expected a whole number >= 3"),
    (["--throws", "4", "--scenario", "missing.yaml"], "missing.yaml"),
])
def test_identify_flight_bad_input_exits_2_with_one_line(tmp_path, arguments, message):
    result = run_cli("identify-flight", "--out", str(tmp_path / "out.yaml"), *arguments,
                     cwd=tmp_path)
    assert_one_line_error(result, message)
    assert not (tmp_path / "out.yaml").exists()


@pytest.mark.slow  # five simulated throws through the sensors, about 50 s
def test_identify_flight_writes_a_scenario_that_loads_back_with_the_identified_filter(
        tmp_path, capsys):
    import re

    from drake_catch.commands import main
    from drake_catch.scenario import Scenario, dump_scenario, load_scenario

    out = tmp_path / "identified.yaml"
    assert main(["identify-flight", "--out", str(out), "--throws", "5", "--seed", "1000",
                 "--crossing-prior"]) == 0
    printed = capsys.readouterr().out
    mean_x, mean_y, std_x, std_y = map(float, re.search(
        r"crossing prior: mean X, Y = ([-\d.]+), ([-\d.]+) m, 1-sigma ([\d.]+), ([\d.]+) cm",
        printed).groups())
    drag = float(re.search(r"drag: k = ([\d.]+) 1/m", printed).group(1))
    prior = float(re.search(r"drag prior 1-sigma (\d+) %", printed).group(1)) / 100
    assert out.read_text().startswith(
        "# predictor.ekf from `drake-catch identify-flight --throws 5 --seed 1000 "
        "--crossing-prior`\n")
    loaded = load_scenario(out)
    ekf = loaded.predictor.ekf
    assert ekf.drag_per_m == pytest.approx(drag, abs=5e-5)
    assert ekf.drag_prior_relative_std == pytest.approx(prior, abs=5e-3)
    assert ekf.drag_per_m != Scenario().predictor.ekf.drag_per_m
    # The thrower aims at home (0, 0.3 m) and scatters by about 10 cm.
    assert ekf.crossing_prior_mean_xy_m == pytest.approx([mean_x, mean_y], abs=5e-4)
    assert ekf.crossing_prior_std_xy_m == pytest.approx([std_x / 100, std_y / 100], abs=5e-4)
    assert abs(mean_x) < 0.15 and abs(mean_y - 0.3) < 0.15 and 0.02 < std_x / 100 < 0.3
    # Everything but the filter is the scenario it was measured in (the defaults here).
    default = Scenario()
    default.predictor.ekf = ekf
    assert dump_scenario(loaded) == dump_scenario(default)


def _true_crossing(times, positions, plane_z: float = -0.4) -> np.ndarray:
    """Where the sampled flight passes Z = plane_z, linearly between the samples around it
    (30 Hz: about 1 mm off for gravity's curvature)."""
    after = int(np.argmax(positions[:, 2] < plane_z))
    assert after > 0, "the sampled flight does not reach the plane"
    a, b = positions[after - 1], positions[after]
    return (a + (plane_z - a[2]) / (b[2] - a[2]) * (b - a))[:2]


def test_the_crossing_prior_is_the_mean_and_spread_of_where_the_throws_cross():
    from drake_catch.lab.crossing_prior import MIN_PRIOR_THROWS, measure_crossing_prior

    rng = np.random.default_rng(5)
    k = 0.06
    tracks, crossings = [], []
    for _ in range(12):
        times, positions = _flight(k, rng, duration_s=1.1)
        crossings.append(_true_crossing(times, positions))
        tracks.append(_track(times, positions, 0.01, rng))
    crossings = np.array(crossings)
    prior = measure_crossing_prior(tracks, NO_OFFSET, k, 4)
    assert prior.throws == 12
    np.testing.assert_allclose(prior.mean_xy_m, crossings.mean(axis=0), atol=0.01)
    np.testing.assert_allclose(prior.std_xy_m, crossings.std(axis=0, ddof=1), rtol=0.1)
    applied = prior.apply(NO_OFFSET)
    assert applied.crossing_prior_mean_xy_m == list(prior.mean_xy_m)
    assert NO_OFFSET.crossing_prior_mean_xy_m is None
    with pytest.raises(ValueError, match=f"the prior needs at least {MIN_PRIOR_THROWS}"):
        measure_crossing_prior(tracks[:MIN_PRIOR_THROWS - 1], NO_OFFSET, k, 4)
