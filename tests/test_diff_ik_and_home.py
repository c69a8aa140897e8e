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
    x = commander.get_output_port().Eval(context)
    q, v = x[:7], x[7:]
    moved = basket_pose_at(robot, q).translation() - basket_pose_at(robot, q_home).translation()
    assert moved[1] == pytest.approx(0.3 * 0.3, abs=0.01)
    assert abs(moved[0]) < 2e-3 and abs(moved[2]) < 2e-3
    # An impossible 50 m/s request: joint speeds stay within 90 % of the limits.
    commander.get_input_port().FixValue(context, [0, 0, 0, 0, 50.0, 0])
    previous = v
    for step in range(1, 200):
        simulator.AdvanceTo(0.3 + step * 0.001)
        v = commander.get_output_port().Eval(context)[7:]
        assert np.all(np.abs(v) <= 0.9 * robot.GetVelocityUpperLimits() + 1e-6)
        assert np.all(np.abs(v - previous) <= PANDA_ACCELERATION_LIMITS_RAD_S2 * 0.001 + 1e-6)
        previous = v
    q = commander.get_output_port().Eval(context)[:7]
    assert np.all(q >= robot.GetPositionLowerLimits())
    assert np.all(q <= robot.GetPositionUpperLimits())
