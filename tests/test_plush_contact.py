"""Piglet's contact model: its numbers by hand, its ODE, the model files, and a Drake drop."""

import math

import pytest
from scipy.integrate import solve_ivp

from drake_catch.world.models import BASKET_SDF, PIGLET_SDF
from drake_catch.world.plush_contact import (
    PlushContactModel,
    combined_pair,
    dissipation_for_restitution,
    hunt_crossley_impact,
    own_values_for_pair,
)
from tests.contact_drops import collision_contact, drop_onto_basket

MODEL = PlushContactModel()


def test_modulus_and_winkler_force_by_hand():
    # 15 lbf on a 323 cm^2 foot at 25 % of 100 mm: 66.72 N / 0.0323 m^2 / 0.25.
    assert MODEL.modulus_pa == pytest.approx(15 * 4.4482216 / 0.0323 / 0.25, rel=1e-9)
    assert MODEL.modulus_pa == pytest.approx(8263, abs=1)
    # F = pi K R x^2 with K = E / (2 R): a 2 cm compression.
    assert MODEL.winkler_force_n(0.02) == pytest.approx(
        math.pi * MODEL.modulus_pa / 0.104 * 0.052 * 0.02 ** 2, rel=1e-9)


def test_winkler_peak_force_against_an_integrated_impact():
    """m x'' = -pi K R x^2 integrated from 7 m/s: the peak force where x' = 0."""
    c = math.pi * MODEL.winkler_modulus_n_m3 * MODEL.radius_m

    def flow(_, y):
        return [y[1], -c * y[0] ** 2 / MODEL.mass_kg]

    def stopped(_, y):
        return y[1]
    stopped.terminal = True
    solution = solve_ivp(flow, (0, 1), [0.0, 7.0], events=stopped, rtol=1e-10, atol=1e-12)
    x_max = solution.y_events[0][0][0]
    assert MODEL.winkler_peak_force_n(7.0) == pytest.approx(c * x_max ** 2, rel=1e-6)
    # The linear stiffness gives the same peak: v sqrt(k m).
    assert 7.0 * math.sqrt(MODEL.stiffness_n_m * MODEL.mass_kg) == pytest.approx(
        c * x_max ** 2, rel=1e-6)


@pytest.mark.slow
def test_undamped_impact_rebounds_fully_and_the_stated_drop_rebounds_at_0_15():
    k = MODEL.stiffness_n_m
    elastic = hunt_crossley_impact(k, 0.0, 0.15, 4.0, gravity_m_s2=0.0)
    assert elastic.restitution == pytest.approx(1.0, abs=1e-6)
    assert elastic.max_compression_m == pytest.approx(4.0 * math.sqrt(0.15 / k), rel=1e-4)
    assert elastic.peak_force_n == pytest.approx(4.0 * math.sqrt(k * 0.15), rel=1e-4)
    drop = hunt_crossley_impact(k, MODEL.dissipation_s_m, 0.15, math.sqrt(2 * 9.81 * 1.0))
    assert drop.restitution == pytest.approx(0.15, abs=1e-6)
    assert drop.restitution ** 2 * 1.0 == pytest.approx(0.0225, abs=1e-4)  # rises 2.2 cm
    with pytest.raises(ValueError, match="restitution"):
        dissipation_for_restitution(k, 0.15, 4.0, 1.2)


@pytest.mark.slow
def test_the_model_files_give_the_pair_the_model_asks_for():
    k_basket, d_basket = collision_contact(BASKET_SDF, "bottom_collision")
    assert d_basket == 0.0
    for geometry in ("body_collision", "head_collision"):
        k, d = combined_pair(*collision_contact(PIGLET_SDF, geometry), k_basket, d_basket)
        assert k == pytest.approx(MODEL.stiffness_n_m, rel=1e-3)
        assert d == pytest.approx(MODEL.dissipation_s_m, rel=1e-3)
    k_own, d_own = own_values_for_pair(MODEL.stiffness_n_m, MODEL.dissipation_s_m,
                                       k_basket, d_basket)
    assert combined_pair(k_own, d_own, k_basket, d_basket) == pytest.approx(
        (MODEL.stiffness_n_m, MODEL.dissipation_s_m), rel=1e-12)


def test_a_tennis_ball_dropped_as_the_itf_drops_it_rebounds_nearly_as_on_concrete():
    """ITF: from 254 cm onto concrete to 135-147 cm, e = 0.73-0.76 (docs/sources.md); the
    1 ms step's own dissipation keeps Drake's rebound at 0.62 (measured)."""
    rebound, _ = drop_onto_basket(math.sqrt(2 * 9.81 * 2.54), "tennis_ball")
    assert 0.58 < rebound < 0.76


@pytest.mark.parametrize("speed_m_s", [math.sqrt(2 * 9.81), 7.0])
@pytest.mark.slow
def test_a_drop_onto_the_basket_rebounds_as_the_model_says(speed_m_s):
    rebound, compression = drop_onto_basket(speed_m_s)
    model = hunt_crossley_impact(MODEL.stiffness_n_m, MODEL.dissipation_s_m, 0.15, speed_m_s)
    # Drake's discrete (1 ms, lagged) solution against the integrated model: measured
    # 0.159 vs 0.150 from 1 m and 0.106 vs 0.096 at 7 m/s.
    assert rebound == pytest.approx(model.restitution, abs=0.02)
    assert compression == pytest.approx(model.max_compression_m, rel=0.15)
    # Neither rigid (sub-millimetre) nor a pillow (the body sphere's 5.2 cm radius).
    assert 0.01 < compression < 0.04
