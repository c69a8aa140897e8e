"""System tests: the whole cell with the oracle, judged from the physics."""

import math

import numpy as np
import pytest

from drake_catch.cell import build_cell
from drake_catch.frames import world_to_paper_point
from drake_catch.scenario import Scenario
from drake_catch.world.aerodynamics import propagate
from tests.simulation import without_robot_safety

pytestmark = pytest.mark.slow  # minutes of simulation: CI's slow stage

# The paper's Table I [s].
FLIGHT_TIME_RANGES = {5.12: (0.815, 1.062), 6.70: (1.135, 1.292)}


@pytest.fixture(scope="module")
def outcomes(default_cell):
    results = {}
    for distance in FLIGHT_TIME_RANGES:
        throws = [default_cell.sample_throw(distance, seed) for seed in range(100, 110)]
        results[distance] = [(throw, default_cell.simulate(throw).outcome) for throw in throws]
    return results


@pytest.mark.parametrize("distance", sorted(FLIGHT_TIME_RANGES))
def test_oracle_catches_at_least_9_of_10(outcomes, distance):
    caught = sum(outcome.caught for _, outcome in outcomes[distance])
    assert caught >= 9, [outcome.outcome for _, outcome in outcomes[distance]]


@pytest.mark.parametrize("distance", sorted(FLIGHT_TIME_RANGES))
def test_times_of_flight_fall_in_the_paper_ranges(outcomes, distance):
    low, high = FLIGHT_TIME_RANGES[distance]
    for throw, outcome in outcomes[distance]:
        assert low <= outcome.time_of_flight_s <= high
        # The plant's flight agrees with the thrower's drag model to a few ms.
        assert outcome.time_of_flight_s == pytest.approx(throw.intended_flight_time_s, abs=0.005)


@pytest.mark.parametrize("distance", sorted(FLIGHT_TIME_RANGES))
def test_caught_throws_have_small_miss_and_reach_the_goal_first(outcomes, distance):
    for _, outcome in outcomes[distance]:
        if outcome.caught:
            # Measured on these 20 throws: 1.9 mm median, 4.2 mm at most.
            assert outcome.miss_distance_m < 0.005
            assert outcome.time_to_goal_s < outcome.time_of_flight_s
            # The commanded joint speeds stay within Franka's limits during the flight,
            # and the impact, met by the drives' reflected inertia, does not spin a
            # joint past its limit either (it did, up to 2.3x, with the links alone).
            assert max(outcome.peak_joint_speed_ratio_in_flight) <= 1.0
            assert max(outcome.peak_joint_speed_ratio) <= 1.0


def test_crossings_scatter_around_home(outcomes):
    crossings = np.array([o.crossing_xy_m for runs in outcomes.values() for _, o in runs])
    home = np.array(Scenario().robot.home_xy_m)
    assert np.linalg.norm(crossings.mean(axis=0) - home) < 0.08
    assert crossings[:, 0].std() > 0.02  # they do scatter


def test_piglet_flies_under_gravity_and_drag(default_cell):
    """The plant's free flight matches the drag law integrated independently (RK4)."""
    throw = default_cell.sample_throw(6.70, 3)
    default_cell.reset(throw)
    simulator = default_cell.simulator()
    simulator.Initialize()
    simulator.AdvanceTo(0.5)
    context = default_cell.plant.GetMyContextFromRoot(simulator.get_context())
    p = world_to_paper_point(default_cell.piglet.EvalPoseInWorld(context).translation())
    with_drag, _ = propagate(throw.position_m, throw.velocity_m_s,
                             default_cell.drag_constant_per_m, 0.5)
    vacuum = throw.position_m + 0.5 * throw.velocity_m_s + 0.5 * np.array([0, -9.81, 0]) * 0.25
    assert np.linalg.norm(p - with_drag) < 0.005  # semi-implicit Euler at 1 ms
    assert np.linalg.norm(p - vacuum) > 0.2  # drag matters a lot (docs/sources.md)


def test_a_goal_offset_on_purpose_is_judged_missed():
    scenario = Scenario()
    scenario.predictor.bias_xy_m = [0.20, 0.0]
    cell = build_cell(scenario)
    outcome = cell.simulate(cell.sample_throw(5.12, 100)).outcome
    assert not outcome.caught
    assert outcome.outcome in ("floor", "left_basket")
    assert outcome.miss_distance_m == pytest.approx(0.20, abs=0.02)
    assert math.isfinite(outcome.time_of_flight_s)


def test_same_seed_same_outcome(default_cell):
    a = default_cell.simulate(default_cell.sample_throw(5.12, 7)).outcome
    b = default_cell.simulate(default_cell.sample_throw(5.12, 7)).outcome
    assert a == b


def rigid_basket(scenario: Scenario) -> Scenario:
    scenario.robot.basket_mount.kind = "rigid"
    return scenario


def test_at_the_ros2_collision_thresholds_a_rigid_basket_catch_ends_in_a_reflex():
    """Franka's safety layer at the ROS 2 driver's thresholds, with the paper's rigid cup:
    Piglet's impact (over 90 N against the 40 N force threshold) stops the arm at once.
    With the safety layer off the same throw is caught, and the violation is recorded."""
    on = build_cell(rigid_basket(Scenario()))
    throw = on.sample_throw(5.12, 100)
    result = on.simulate(throw).outcome
    assert result.outcome == "reflex" and not result.caught
    assert result.safety_violation_kind in ("joint_torque", "cartesian_force")
    assert result.decided_time_s == result.safety_violation_time_s
    assert 0.0 <= result.safety_violation_time_s - result.first_contact_time_s < 0.05
    assert max(np.abs(result.peak_external_wrench[:3])) > 40.0  # up to the reflex
    off = build_cell(without_robot_safety(rigid_basket(Scenario()))).simulate(throw).outcome
    assert off.caught and off.safety_violation_time_s == result.safety_violation_time_s
    assert max(np.abs(off.peak_external_wrench[:3])) > 90.0  # the whole impact


def test_the_default_sprung_basket_catches_within_the_ros2_thresholds():
    """The default cell (sprung basket, safety layer on at the ROS 2 thresholds): the
    oracle's catches end caught, not in a reflex, the force on the arm well under 40 N
    (measured on these 10 throws: 10 caught, 22.5 N at most; the rigid cup: over 40 N)."""
    cell = build_cell(Scenario())
    outcomes = [cell.simulate(cell.sample_throw(distance, seed)).outcome
                for distance in FLIGHT_TIME_RANGES for seed in range(100, 105)]
    assert sum(o.caught for o in outcomes) >= 9, [o.outcome for o in outcomes]
    assert not any(o.outcome == "reflex" for o in outcomes)
    assert max(max(np.abs(o.peak_external_wrench[:3])) for o in outcomes) < 28.0
