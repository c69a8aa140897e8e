"""Home posture from IK, and Drake's differential IK within the Panda's limits."""

import math

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from drake_catch.control.diff_ik import (
    PANDA_ACCELERATION_LIMITS_RAD_S2,
    DifferentialIkCommander,
    make_diff_ik_parameters,
)
from drake_catch.control.home_pose import (
    HOME_LIMIT_MARGIN_RAD,
    basket_axis_world,
    basket_pose_at,
    make_robot_plant,
    manipulability,
    solve_home_posture,
)
from drake_catch.frames import plane_point_to_world
from drake_catch.scenario import DiffIkConfig, ScenarioError
from drake_catch.world.models import BASKET_CENTER_FRAME


@pytest.fixture(scope="module")
def robot():
    plant, _ = make_robot_plant()
    return plant


def test_home_puts_the_basket_on_the_plane_tilted_toward_the_thrower(robot):
    q = np.array(solve_home_posture(0.0, 0.30, 35.0))
    X = basket_pose_at(robot, q)
    assert np.allclose(X.translation(), plane_point_to_world(np.array([0.0, 0.30])), atol=2e-4)
    axis = X.rotation().matrix()[:, 2]
    assert math.degrees(math.acos(axis @ basket_axis_world(35.0))) < 0.2
    # 35 deg from vertical, leaning toward the thrower (world +x).
    assert math.degrees(math.acos(axis[2])) == pytest.approx(35.0, abs=0.2)
    assert axis[0] > 0


def test_home_is_away_from_limits_and_singularities(robot):
    q = np.array(solve_home_posture(0.0, 0.30, 35.0))
    lower, upper = robot.GetPositionLowerLimits(), robot.GetPositionUpperLimits()
    assert np.all(q - lower >= HOME_LIMIT_MARGIN_RAD - 1e-6)
    assert np.all(upper - q >= HOME_LIMIT_MARGIN_RAD - 1e-6)
    assert manipulability(robot, q) > 0.1


def test_unreachable_home_is_a_scenario_error():
    with pytest.raises(ScenarioError, match="robot.home_xy_m"):
        solve_home_posture(0.0, 3.0, 35.0)


def test_parameters_carry_franka_limits(robot):
    q = np.array(solve_home_posture(0.0, 0.30, 35.0))
    params = make_diff_ik_parameters(robot, DiffIkConfig(), q, 0.001)
    lower, upper = params.get_joint_velocity_limits()
    assert np.allclose(upper, 0.9 * robot.GetVelocityUpperLimits())
    lower_a, upper_a = params.get_joint_acceleration_limits()
    assert np.allclose(upper_a, [15, 7.5, 10, 12.5, 15, 20, 20])
    assert params.get_time_step() == 0.001


def test_commander_tracks_a_feasible_velocity_and_respects_limits(robot):
    q_home = np.array(solve_home_posture(0.0, 0.30, 35.0))
    commander = DifferentialIkCommander(robot, BASKET_CENTER_FRAME, DiffIkConfig(), q_home,
                                        1000.0)
    simulator = Simulator(commander)
    context = simulator.get_mutable_context()
    # 0.3 m/s sideways (world y = paper X): feasible, so tracked exactly after ramp-up.
    commander.get_input_port().FixValue(context, [0, 0, 0, 0, 0.3, 0])
    simulator.AdvanceTo(0.3)
    x = commander.GetOutputPort("desired_state").Eval(context)
    q, v = x[:7], x[7:]
    moved = basket_pose_at(robot, q).translation() - basket_pose_at(robot, q_home).translation()
    assert moved[1] == pytest.approx(0.3 * 0.3, abs=0.01)
    assert abs(moved[0]) < 2e-3 and abs(moved[2]) < 2e-3
    # An impossible 50 m/s request: joint speeds stay within 90 % of the limits.
    commander.get_input_port().FixValue(context, [0, 0, 0, 0, 50.0, 0])
    previous = v
    for step in range(1, 200):
        simulator.AdvanceTo(0.3 + step * 0.001)
        v = commander.GetOutputPort("desired_state").Eval(context)[7:]
        assert np.all(np.abs(v) <= 0.9 * robot.GetVelocityUpperLimits() + 1e-6)
        assert np.all(np.abs(v - previous) <= PANDA_ACCELERATION_LIMITS_RAD_S2 * 0.001 + 1e-6)
        previous = v
    q = commander.GetOutputPort("desired_state").Eval(context)[:7]
    assert np.all(q >= robot.GetPositionLowerLimits())
    assert np.all(q <= robot.GetPositionUpperLimits())


def _basket_speed_after_reversal(robot, follow_nearest_feasible: bool):
    """Basket speeds (ms by ms) when a 0.6 m/s sideways command reverses at once."""
    q_home = np.array(solve_home_posture(0.0, 0.30, 35.0))
    config = DiffIkConfig(follow_nearest_feasible=follow_nearest_feasible)
    commander = DifferentialIkCommander(robot, BASKET_CENTER_FRAME, config, q_home, 1000.0)
    simulator = Simulator(commander)
    context = simulator.get_mutable_context()
    commander.get_input_port().FixValue(context, [0, 0, 0, 0, 0.6, 0])
    simulator.AdvanceTo(0.3005)  # moving at 0.6 m/s along world y
    commander.get_input_port().FixValue(context, [0, 0, 0, 0, -0.6, 0])
    plant_context = robot.CreateDefaultContext()
    frame = robot.GetFrameByName(BASKET_CENTER_FRAME)
    speeds, previous = [], commander.GetOutputPort("desired_state").Eval(context)[7:]
    for step in range(1, 400):
        simulator.AdvanceTo(0.3005 + step * 0.001)  # one update per step, mid-period
        x = commander.GetOutputPort("desired_state").Eval(context)
        assert np.all(np.abs(x[7:] - previous) <= PANDA_ACCELERATION_LIMITS_RAD_S2 * 0.001
                      + 1e-6)
        previous = x[7:]
        robot.SetPositionsAndVelocities(plant_context, x)
        V = frame.CalcSpatialVelocityInWorld(plant_context)
        speeds.append((V.translational()[1], np.linalg.norm(V.rotational())))
    return np.array(speeds)


def test_an_infeasible_reversal_is_followed_as_near_as_the_joints_allow(robot):
    # Reversing 0.6 m/s within one step is impossible for the joints. Following the
    # nearest feasible command decelerates the basket along its line at about the
    # 5.6 m/s^2 the joints allow at home (control/reach.py) and turns it round within
    # 0.3 s; braking every joint (the old fallback) takes longer, speeds the basket up
    # first and spins it.
    braked = _basket_speed_after_reversal(robot, False)
    nearest = _basket_speed_after_reversal(robot, True)

    def reversed_at(speeds):
        below = speeds[:, 0] <= -0.55
        return int(np.argmax(below)) if below.any() else len(speeds)

    assert reversed_at(nearest) < reversed_at(braked)
    # 1.15 m/s of change at 5.6 m/s^2 takes at least 0.2 s.
    assert 200 <= reversed_at(nearest) <= 300
    assert nearest[:, 0].max() <= 0.6 + 1e-3 and braked[:, 0].max() > 0.65
    assert nearest[:, 1].max() < 0.1 < braked[:, 1].max()
