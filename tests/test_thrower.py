"""The thrower's distributions: flight times as in the paper's Table I, aim scatter."""

import numpy as np
import pytest

from drake_catch.scenario import AerodynamicsConfig, ThrowConfig
from drake_catch.world.aerodynamics import drag_constant_per_m, propagate_to_plane
from drake_catch.world.thrower import flight_time_quantiles, sample_flight_time, sample_throw

CONFIG = ThrowConfig()
K = drag_constant_per_m(AerodynamicsConfig(), 0.15)
HOME = np.array([0.0, 0.30])


def test_quantiles_at_paper_distances_and_between():
    assert flight_time_quantiles(5.12, CONFIG.flight_times) == pytest.approx((0.815, 0.974, 1.062))
    assert flight_time_quantiles(6.70, CONFIG.flight_times) == pytest.approx((1.135, 1.206, 1.292))
    mid = flight_time_quantiles(5.91, CONFIG.flight_times)
    assert mid == pytest.approx(((0.815 + 1.135) / 2, (0.974 + 1.206) / 2, (1.062 + 1.292) / 2))
    short = flight_time_quantiles(5.12 / 4, CONFIG.flight_times)
    assert short == pytest.approx((0.815 / 2, 0.974 / 2, 1.062 / 2))


@pytest.mark.parametrize("distance, low, median, high", [
    (5.12, 0.815, 0.974, 1.062), (6.70, 1.135, 1.206, 1.292)])
def test_flight_time_draws_reproduce_the_table(distance, low, median, high):
    rng = np.random.default_rng(3)
    draws = np.array([sample_flight_time((low, median, high), rng) for _ in range(20000)])
    assert draws.min() >= low and draws.max() <= high
    assert np.median(draws) == pytest.approx(median, abs=0.005)
    assert draws.min() == pytest.approx(low, abs=0.005)
    assert draws.max() == pytest.approx(high, abs=0.005)


def test_throw_reaches_its_aim_point_at_its_flight_time():
    throw = sample_throw(CONFIG, 6.70, HOME, K, seed=11)
    crossing = propagate_to_plane(throw.position_m, throw.velocity_m_s, K, -0.4)
    assert crossing.time_to_cross_s == pytest.approx(throw.intended_flight_time_s, abs=1e-6)
    assert np.allclose(crossing.position_m[:2], throw.aim_xy_m, atol=1e-5)
    assert throw.position_m[2] == pytest.approx(-0.4 + 6.70)


def test_throws_are_reproducible_and_human():
    a = sample_throw(CONFIG, 5.12, HOME, K, seed=5)
    b = sample_throw(CONFIG, 5.12, HOME, K, seed=5)
    c = sample_throw(CONFIG, 5.12, HOME, K, seed=6)
    assert np.array_equal(a.velocity_m_s, b.velocity_m_s)
    assert not np.array_equal(a.velocity_m_s, c.velocity_m_s)
    speeds = [np.linalg.norm(sample_throw(CONFIG, d, HOME, K, s).velocity_m_s)
              for s in range(40) for d in (5.12, 6.70)]
    assert 6.0 < min(speeds) and max(speeds) < 12.0  # an underarm lob, not a pitch


def test_aim_scatter_follows_the_configured_spread():
    aims = np.array([sample_throw(CONFIG, 5.12, HOME, K, s).aim_xy_m for s in range(400)])
    spread = aims - HOME
    assert np.abs(spread[:, 0]).max() <= 2.5 * CONFIG.aim_x_std_m + 1e-12
    # A normal truncated at 2.5 sigma keeps 96 % of its standard deviation.
    assert spread[:, 0].std() == pytest.approx(0.96 * CONFIG.aim_x_std_m, rel=0.15)
    assert spread[:, 1].std() == pytest.approx(0.96 * CONFIG.aim_y_std_m, rel=0.15)
