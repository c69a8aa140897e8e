"""The basket's reach in the plane (control/reach.py) and the agile home posture."""

import math

import numpy as np
import pytest
from pydrake.multibody.inverse_kinematics import DoDifferentialInverseKinematics
from pydrake.multibody.tree import JacobianWrtVariable

from drake_catch.control.diff_ik import PANDA_ACCELERATION_LIMITS_RAD_S2, make_diff_ik_parameters
from drake_catch.control.home_pose import (
    HOME_LIMIT_MARGIN_RAD,
    basket_axis_world,
    basket_pose_at,
    make_robot_plant,
    solve_home_posture,
)
from drake_catch.control.reach import TABLE_DIRECTIONS, plane_reach, reach_along, reach_table
from drake_catch.control.velocity_controller import travel_time_model
from drake_catch.frames import paper_to_world_vector, plane_point_to_world
from drake_catch.scenario import ControllerConfig, DiffIkConfig
from drake_catch.world.models import BASKET_CENTER_FRAME

PLANT, _ = make_robot_plant()
VELOCITY_LIMITS = 0.9 * PLANT.GetVelocityUpperLimits()
CENTRED = np.array(solve_home_posture(0.0, 0.3, 35.0))
AGILE = np.array(solve_home_posture(0.0, 0.3, 35.0, "agile", True))


def test_the_agile_posture_puts_the_basket_home_within_the_joint_margins():
    X_WC = basket_pose_at(PLANT, AGILE)
    assert np.allclose(X_WC.translation(), plane_point_to_world(np.array([0.0, 0.3])),
                       atol=2e-4)
    axis = X_WC.rotation().matrix()[:, 2]
    assert math.degrees(math.acos(min(1.0, axis @ basket_axis_world(35.0)))) < 0.2
    assert np.all(AGILE >= PLANT.GetPositionLowerLimits() + HOME_LIMIT_MARGIN_RAD - 1e-6)
    assert np.all(AGILE <= PLANT.GetPositionUpperLimits() - HOME_LIMIT_MARGIN_RAD + 1e-6)


def test_the_agile_posture_reaches_further_than_the_centred_one():
    centred = plane_reach(PLANT, CENTRED, VELOCITY_LIMITS, free_spin=True)
    agile = plane_reach(PLANT, AGILE, VELOCITY_LIMITS, free_spin=True)
    assert agile.speed_m_s > 1.3 * centred.speed_m_s
    assert agile.acceleration_m_s2 > 1.3 * centred.acceleration_m_s2


def test_a_free_spin_never_reaches_less_and_the_reach_scales_with_the_limits():
    held = plane_reach(PLANT, CENTRED, VELOCITY_LIMITS, free_spin=False)
    free = plane_reach(PLANT, CENTRED, VELOCITY_LIMITS, free_spin=True)
    assert free.speed_m_s >= held.speed_m_s - 1e-9
    assert free.acceleration_m_s2 >= held.acceleration_m_s2 - 1e-9
    half = plane_reach(PLANT, CENTRED, 0.5 * VELOCITY_LIMITS, free_spin=False)
    assert half.speed_m_s == pytest.approx(0.5 * held.speed_m_s, rel=1e-6)


@pytest.mark.parametrize("q_name", ["CENTRED", "AGILE"])
@pytest.mark.parametrize("direction", [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.6, -0.8, 0.0)])
def test_drakes_differential_ik_accelerates_the_basket_up_to_the_reach(q_name, direction):
    # Drake's own QP, from rest, asked for 1.7 m/s along a direction in one 1 ms step
    # under the same joint limits: the basket speed it gives after that step is at most
    # the reach's acceleration times the step, and comes within 10 % of it.
    q = {"CENTRED": CENTRED, "AGILE": AGILE}[q_name]
    reach = plane_reach(PLANT, q, VELOCITY_LIMITS, free_spin=False, directions_P=[direction])
    params = make_diff_ik_parameters(PLANT, DiffIkConfig(), q, 0.001)
    context = PLANT.CreateDefaultContext()
    PLANT.SetPositions(context, q)
    frame = PLANT.GetFrameByName(BASKET_CENTER_FRAME)
    J = PLANT.CalcJacobianSpatialVelocity(context, JacobianWrtVariable.kV, frame, [0, 0, 0],
                                          PLANT.world_frame(), PLANT.world_frame())
    V = np.concatenate([np.zeros(3), 1.7 * paper_to_world_vector(np.array(direction))])
    result = DoDifferentialInverseKinematics(q, np.zeros(7), V, J, params)
    v = np.asarray(result.joint_velocities).ravel()
    # (its solver tolerance oversteps a limit by up to 1 %; the commander clips that)
    assert np.all(np.abs(v) <= PANDA_ACCELERATION_LIMITS_RAD_S2 * 0.001 * 1.01)
    achieved_m_s2 = float(np.linalg.norm((J @ v)[3:])) / 0.001
    assert achieved_m_s2 <= reach.acceleration_m_s2 * 1.01
    assert achieved_m_s2 >= 0.9 * reach.acceleration_m_s2


def test_the_reach_table_holds_each_direction_and_its_slowest_is_the_plane_reach():
    table = reach_table(PLANT, CENTRED, VELOCITY_LIMITS, free_spin=True)
    assert len(table) == TABLE_DIRECTIONS
    slowest = plane_reach(PLANT, CENTRED, VELOCITY_LIMITS, free_spin=True)
    # plane_reach tries every 45 degrees, the table every 22.5: never slower than it.
    assert min(r.speed_m_s for r in table) <= slowest.speed_m_s + 1e-9
    assert table[0] == plane_reach(PLANT, CENTRED, VELOCITY_LIMITS, True,
                                   (np.array([1.0, 0.0, 0.0]),))
    # A direction and its opposite share an entry; the nearest one is chosen.
    assert reach_along(table, np.array([-1.0, 0.0])) is table[0]
    assert reach_along(table, np.array([0.0, -0.3])) is table[TABLE_DIRECTIONS // 2]
    tilted = np.array([math.cos(math.radians(30.0)), math.sin(math.radians(30.0))])
    assert reach_along(table, tilted) is table[1]  # 22.5 is nearer 30 than 45 is


def test_a_travel_time_capped_at_the_joints_reach_is_the_closed_form_of_the_slower_arm():
    # Far from the goal the proportional law saturates: a trapezoid at the capped speed
    # and acceleration, t = d / v + v / a (the approach adds the tail within tolerance).
    config = ControllerConfig()
    table = reach_table(PLANT, CENTRED, VELOCITY_LIMITS, free_spin=False)
    assert table[0].speed_m_s < config.max_speed_m_s  # the joints, not Franka's 1.7 m/s
    home, goal = np.array([0.0, 0.3]), np.array([0.6, 0.3])
    capped = travel_time_model(config, table)(home, goal, 0.0375)
    free = travel_time_model(config)(home, goal, 0.0375)
    speed = min(config.max_speed_m_s, table[0].speed_m_s)
    acceleration = min(config.max_acceleration_m_s2, table[0].acceleration_m_s2)
    trapezoid = 0.6 / speed + speed / acceleration
    assert free < capped
    assert trapezoid - 0.1 < capped < trapezoid + 0.1
