"""Quadratic drag: the force law, the AirDrag system, and the flight integrator."""

import math

import numpy as np
import pytest
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.plant import MultibodyPlant

from drake_catch.scenario import AerodynamicsConfig
from drake_catch.world.aerodynamics import (
    drag_constant_per_m,
    drag_force_N,
    propagate,
    propagate_to_plane,
    solve_launch_velocity,
)
from drake_catch.world.air_drag import AirDrag
from drake_catch.world.models import add_piglet

CONFIG = AerodynamicsConfig()


def test_drag_force_formula():
    v = np.array([3.0, -4.0, 12.0])  # |v| = 13 m/s
    expected_magnitude = 0.5 * 1.2 * 1.0 * 0.015 * 13.0**2
    force = drag_force_N(v, CONFIG)
    assert np.linalg.norm(force) == pytest.approx(expected_magnitude)
    assert np.allclose(force / np.linalg.norm(force), -v / 13.0)
    assert np.allclose(drag_force_N(np.zeros(3), CONFIG), 0.0)


def test_air_drag_system_output():
    plant = MultibodyPlant(0.001)
    add_piglet(plant)
    plant.Finalize()
    piglet = plant.GetBodyByName("piglet")
    drag = AirDrag(piglet, CONFIG)
    context = drag.CreateDefaultContext()
    velocities = [SpatialVelocity() for _ in range(plant.num_bodies())]
    velocities[int(piglet.index())] = SpatialVelocity(w=[5, 0, 0], v=[-8.0, 0.0, 6.0])
    drag.get_input_port().FixValue(context, velocities)
    (force,) = drag.get_output_port().Eval(context)
    assert force.body_index == piglet.index()
    assert np.allclose(force.F_Bq_W.translational(), -0.5 * 1.2 * 0.015 * 10.0 * np.array(
        [-8.0, 0.0, 6.0]))
    assert np.allclose(force.F_Bq_W.rotational(), 0.0)


def test_drag_free_flight_is_a_parabola():
    p0, v0, t = np.array([0.1, 0.4, 6.3]), np.array([0.2, 5.0, -7.0]), 1.1
    p, v = propagate(p0, v0, 0.0, t)
    assert np.allclose(p, p0 + v0 * t + 0.5 * np.array([0, -9.81, 0]) * t * t, atol=1e-9)
    assert np.allclose(v, v0 + np.array([0, -9.81 * t, 0]), atol=1e-9)


def test_plane_crossing_drag_free_matches_analytic():
    p0, v0 = np.array([0.1, 0.4, 6.3]), np.array([0.2, 5.0, -7.0])
    crossing = propagate_to_plane(p0, v0, 0.0, -0.4)
    t = (6.3 + 0.4) / 7.0
    assert crossing.time_to_cross_s == pytest.approx(t, abs=1e-9)
    assert crossing.position_m[1] == pytest.approx(0.4 + 5.0 * t - 4.905 * t * t, abs=1e-9)
    assert propagate_to_plane(p0, -v0, 0.0, -0.4) is None  # flying away


def test_terminal_velocity():
    k = drag_constant_per_m(CONFIG, 0.15)
    _, v = propagate([0, 100, 10], [0, 0, 0], k, 20.0)
    assert -v[1] == pytest.approx(math.sqrt(9.81 / k), rel=1e-6)


@pytest.mark.parametrize("distance, flight_time, speed, angle", [
    # docs/sources.md, "with drag (calc), equal heights" (Cd 1.0, 0.15 kg, A 0.015 m^2).
    (5.12, 0.974, 8.09, 39.2),
    (6.70, 1.206, 9.61, 42.7),
])
def test_launch_solution_matches_the_sources_drag_calculation(distance, flight_time, speed, angle):
    k = drag_constant_per_m(CONFIG, 0.15)
    v = solve_launch_velocity([0, 0, distance], [0, 0, 0], flight_time, k)
    assert np.linalg.norm(v) == pytest.approx(speed, abs=0.01)
    assert math.degrees(math.atan2(v[1], -v[2])) == pytest.approx(angle, abs=0.1)
    p, _ = propagate([0, 0, distance], v, k, flight_time)
    assert np.allclose(p, 0.0, atol=1e-6)


def test_a_vertical_drag_flight_matches_its_closed_form_up_and_down():
    # Straight up with quadratic drag and gravity: with c = sqrt(g k) and
    # phi0 = atan(v0 sqrt(k / g)), v(t) = sqrt(g / k) tan(phi0 - c t) and
    # y(t) = ln(cos(phi0 - c t) / cos(phi0)) / k until the apex; from rest,
    # v(t) = -sqrt(g / k) tanh(c t) and y(t) = -ln(cosh(c t)) / k. RK4 at 5 ms is
    # within 1e-9 m of both, so every coefficient of its stages matters.
    k, g = drag_constant_per_m(CONFIG, 0.15), 9.81
    c, v_terminal = math.sqrt(g * k), math.sqrt(g / k)
    v0, t = 7.0, 0.45
    phi0 = math.atan(v0 / v_terminal)
    assert phi0 - c * t > 0  # still rising
    p, v = propagate([0.2, 1.0, 3.0], [0.0, v0, 0.0], k, t)
    assert p == pytest.approx([0.2, 1.0 + math.log(math.cos(phi0 - c * t) / math.cos(phi0)) / k,
                               3.0], abs=1e-9)
    assert v == pytest.approx([0.0, v_terminal * math.tan(phi0 - c * t), 0.0], abs=1e-9)
    p, v = propagate([0.0, 2.0, 0.0], [0.0, 0.0, 0.0], k, 0.8)
    assert p[1] == pytest.approx(2.0 - math.log(math.cosh(c * 0.8)) / k, abs=1e-9)
    assert v[1] == pytest.approx(-v_terminal * math.tanh(c * 0.8), abs=1e-9)


def test_a_level_drag_flight_without_gravity_along_it_slows_as_one_over_time():
    # Along a horizontal axis the drag alone acts on that component only when the
    # others are zero: v(t) = v0 / (1 + k v0 t), x(t) = ln(1 + k v0 t) / k. Gravity
    # adds a vertical speed, so this holds over a short time to 1e-4 m (checked
    # against the full flight's own steps at 1 ms).
    k = drag_constant_per_m(CONFIG, 0.15)
    for axis in (0, 2):
        v0 = np.zeros(3)
        v0[axis] = -9.0
        coarse, _ = propagate(np.zeros(3), v0, k, 0.05)
        fine, _ = propagate(np.zeros(3), v0, k, 0.05, step_s=0.001)
        assert coarse == pytest.approx(fine, abs=1e-10)
        assert coarse[axis] == pytest.approx(-math.log(1 + k * 9.0 * 0.05) / k, abs=1e-4)


def test_the_drag_coefficient_scales_the_force_and_the_constant():
    # Cd 0.8 (not the default 1.0, which hides a division by it).
    config = AerodynamicsConfig(drag_coefficient=0.8)
    v = np.array([3.0, -4.0, 12.0])  # |v| = 13 m/s
    force = drag_force_N(v, config)
    assert np.linalg.norm(force) == pytest.approx(0.5 * 1.2 * 0.8 * 0.015 * 13.0**2)
    assert drag_constant_per_m(config, 0.15) == pytest.approx(0.5 * 1.2 * 0.8 * 0.015 / 0.15)


def test_a_duration_under_one_step_is_a_single_rk4_step():
    from drake_catch.world.aerodynamics import _rk4_step

    k = drag_constant_per_m(CONFIG, 0.15)
    p, v = propagate([0.0, 1.0, 3.0], [0.5, 2.0, -8.0], k, 0.004)
    assert (*p, *v) == _rk4_step((0.0, 1.0, 3.0, 0.5, 2.0, -8.0), k, 0.004)


def test_the_plane_crossing_edges_start_time_limit_floor_and_velocity():
    # Drag-free, so the crossing is analytic: from Z = 0 at -7 m/s, crossing at 0.4/7 s.
    p0, v0 = np.array([0.1, 0.4, 0.0]), np.array([0.2, 1.0, -7.0])
    t = 0.4 / 7.0
    crossing = propagate_to_plane(p0, v0, 0.0, -0.4)
    assert crossing.velocity_m_s == pytest.approx([0.2, 1.0 - 9.81 * t, -7.0], abs=1e-9)
    # Starting on the plane is no crossing (it has happened); nor is one past max_time_s:
    # within the time limit's own step (10 ms, two whole steps) it still is not reached.
    assert propagate_to_plane(np.array([0.0, 1.0, -0.4]), v0, 0.0, -0.4) is None
    assert propagate_to_plane(p0, v0, 0.0, -0.4, max_time_s=0.05) is None
    late = np.array([0.0, 1.0, -0.4 + 7.0 * 0.012])  # crosses 12 ms later
    assert propagate_to_plane(late, v0, 0.0, -0.4, max_time_s=0.01) is None
    assert propagate_to_plane(late, v0, 0.0, -0.4, max_time_s=0.015) is not None
    # A slow flight needing 3.5 s is beyond the default 3 s.
    slow = np.array([0.0, 50.0, 3.1])
    assert propagate_to_plane(slow, np.array([0.0, 0.0, -1.0]), 0.0, -0.4) is None
    assert propagate_to_plane(slow, np.array([0.0, 0.0, -1.0]), 0.0, -0.4, max_time_s=4.0)
    # The floor is a height (Y): a flight that drops below it first never arrives, and
    # a depth (Z) below the floor's value means nothing.
    low = np.array([0.0, 0.2, 3.0])
    assert propagate_to_plane(low, np.array([0.0, 0.0, -7.0]), 0.0, -0.4, floor_y_m=-0.5) is None
    assert propagate_to_plane(low, np.array([0.0, 0.0, -7.0]), 0.0, -0.4,
                              floor_y_m=-1.0) is not None
    high = np.array([0.0, 3.0, 3.0])
    assert propagate_to_plane(high, np.array([0.0, 0.0, -7.0]), 0.0, -0.4,
                              floor_y_m=1.0) is not None


def test_the_drag_free_launch_velocity_is_the_closed_form_without_a_newton_step():
    p0, target, flight_time = np.array([0.1, 1.2, 6.3]), np.array([0.05, 0.3, -0.4]), 1.1
    gravity = np.array([0.0, -9.81, 0.0])
    expected = (target - p0) / flight_time - 0.5 * gravity * flight_time
    np.testing.assert_allclose(solve_launch_velocity(p0, target, flight_time, 0.0), expected,
                               rtol=0, atol=1e-14)


def test_an_unreachable_target_is_refused_naming_it():
    # 10 m in 0.1 s against a drag constant of 5 /m: Newton finds no launch velocity.
    with pytest.raises(ValueError, match=r"^no launch velocity reaches \[10\.123, 1\.0, 0\.0\] "
                                         r"in 0\.100 s$"):
        solve_launch_velocity([0.0, 0.0, 0.0], [10.1234, 1.0, 0.0], 0.1, 5.0)
