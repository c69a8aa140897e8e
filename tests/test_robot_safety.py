"""Franka's safety layer: external torques and wrench against Franka's DH table by hand."""

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity
from pydrake.systems.analysis import Simulator

from drake_catch.cell import build_cell
from drake_catch.control.home_pose import make_robot_plant
from drake_catch.frames import ROBOT_BASE_IN_WORLD_M
from drake_catch.robot_safety import (
    EndEffectorWrenchEstimator,
    Violation,
    exceeds_lower,
    first_violation,
)
from drake_catch.scenario import CollisionBehaviorConfig, Scenario
from drake_catch.world.models import BASKET_CENTER_FRAME
from tests.panda_dh import DH_A, DH_ALPHA, DH_D, craig_transform

ROS2 = CollisionBehaviorConfig()
V_MAX = np.array([2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61])


def dh_joint_axes(q) -> list[tuple[np.ndarray, np.ndarray]]:
    """(origin, z axis) of joints 1-7 in the world, from Franka's DH table."""
    T = np.eye(4)
    T[:3, 3] = ROBOT_BASE_IN_WORLD_M  # the base is welded unrotated
    axes = []
    for i in range(7):
        T = T @ craig_transform(DH_A[i], DH_D[i], DH_ALPHA[i], q[i])
        axes.append((T[:3, 3].copy(), T[:3, 2].copy()))
    return axes


def dh_torques_of_force(q, point_W, force_W) -> np.ndarray:
    """tau_i = (z_i x (p - o_i)) . F: a force at a point on the arm's last link."""
    return np.array([np.cross(z, point_W - o) @ force_W for o, z in dh_joint_axes(q)])


@pytest.fixture(scope="module")
def toy_at_rest_in_the_basket():
    """Piglet set into the basket at home and simulated for 1.5 s, undisturbed."""
    scenario = Scenario()
    scenario.judge.robot_safety = False
    cell = build_cell(scenario)
    cell.reset(cell.sample_throw(5.12, 0))
    simulator = Simulator(cell.diagram, cell.simulator().get_context().Clone())
    root = simulator.get_mutable_context()
    plant_context = cell.plant.GetMyMutableContextFromRoot(root)
    X_WC = cell.plant.GetFrameByName(BASKET_CENTER_FRAME).CalcPoseInWorld(plant_context)
    # Lying across the cup (snout along the basket centre frame's x), 4.5 cm inside.
    X_CB = RigidTransform([0.0, 0.0, -0.045])
    cell.plant.SetFreeBodyPose(plant_context, cell.piglet, X_WC @ X_CB)
    cell.plant.SetFreeBodySpatialVelocity(plant_context, cell.piglet, SpatialVelocity.Zero())
    simulator.AdvanceTo(1.5)
    return cell, root


def test_a_resting_toy_loads_the_joints_with_its_weight_through_the_dh_jacobian(
        toy_at_rest_in_the_basket):
    cell, root = toy_at_rest_in_the_basket
    plant_context = cell.plant.GetMyContextFromRoot(root)
    V = cell.plant.EvalBodySpatialVelocityInWorld(plant_context, cell.piglet)
    assert np.linalg.norm(V.translational()) < 1e-3  # settled
    q = cell.plant.GetPositions(plant_context, cell.plant.GetModelInstanceByName("panda"))
    p_com = cell.plant.EvalBodyPoseInWorld(plant_context, cell.piglet).translation()
    weight = np.array([0.0, 0.0, -9.81 * cell.piglet.default_mass()])
    expected = dh_torques_of_force(q, p_com, weight)
    judge_context = cell.judge.GetMyContextFromRoot(root)
    tau = cell.judge.external_torque(judge_context)
    assert np.abs(expected).max() > 0.3  # a real load, not zeros compared with zeros
    assert tau == pytest.approx(expected, abs=0.01 + 0.02 * np.abs(expected).max())


def test_the_wrench_estimate_is_the_weight_and_its_moment_about_the_basket_centre(
        toy_at_rest_in_the_basket):
    cell, root = toy_at_rest_in_the_basket
    plant_context = cell.plant.GetMyContextFromRoot(root)
    p_com = cell.plant.EvalBodyPoseInWorld(plant_context, cell.piglet).translation()
    p_C = cell.plant.GetFrameByName(BASKET_CENTER_FRAME).CalcPoseInWorld(
        plant_context).translation()
    weight = np.array([0.0, 0.0, -9.81 * cell.piglet.default_mass()])
    wrench = cell.judge.external_wrench(cell.judge.GetMyContextFromRoot(root))
    assert wrench[:3] == pytest.approx(weight, abs=0.03)
    assert wrench[3:] == pytest.approx(np.cross(p_com - p_C, weight), abs=0.005)


def test_the_wrench_estimator_inverts_a_hand_computed_jacobian_product():
    plant, _ = make_robot_plant()
    estimator = EndEffectorWrenchEstimator(plant, BASKET_CENTER_FRAME)
    q = np.array([0.1, -0.4, 0.2, -2.0, 0.3, 1.8, 0.5])
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    p_C = plant.GetFrameByName(BASKET_CENTER_FRAME).CalcPoseInWorld(context).translation()
    force = np.array([20.0, -5.0, 30.0])
    offset = np.array([0.02, -0.03, 0.05])  # the force acts off the basket centre
    tau = dh_torques_of_force(q, p_C + offset, force)
    wrench = estimator.wrench(q, tau)
    assert wrench[:3] == pytest.approx(force, abs=1e-6)
    assert wrench[3:] == pytest.approx(np.cross(offset, force), abs=1e-6)


def test_the_first_violation_is_speed_then_torque_then_force():
    zero7, zero6 = np.zeros(7), np.zeros(6)
    assert first_violation(V_MAX * 0.99, V_MAX, np.array(ROS2.upper_torque_thresholds) * 0.99,
                           np.array(ROS2.upper_force_thresholds) * 0.99, ROS2) is None
    fast = V_MAX * 0.5
    fast[4] = -2.8
    violation = first_violation(fast, V_MAX, zero7, zero6, ROS2)
    assert violation == Violation("joint_speed", 5, -2.8, 2.61)
    assert violation.describe() == "joint 5 speed 2.80 rad/s > 2.61 rad/s"
    torque = zero7.copy()
    torque[[1, 3]] = [36.0, -33.0]  # joint 4 is further over its 30 N m than joint 2
    violation = first_violation(zero7, V_MAX, torque, np.full(6, 100.0), ROS2)
    assert (violation.kind, violation.index, violation.limit) == ("joint_torque", 4, 30.0)
    assert violation.describe() == "joint 4 external torque 33.00 N m > 30 N m"
    wrench = zero6.copy()
    wrench[2] = 41.0
    violation = first_violation(zero7, V_MAX, zero7, wrench, ROS2)
    assert violation.describe() == "external Fz 41.0 N > 40 N"


def test_a_moment_is_described_in_newton_metres_from_the_first_moment_component():
    # Components 0-2 are forces [N], 3-5 moments [N m] (Franka's order).
    for index, name, unit in ((2, "Fz", "N"), (3, "Mx", "N m"), (5, "Mz", "N m")):
        described = Violation("cartesian_force", index, -31.25, 30.0).describe()
        assert described == f"external {name} 31.2 {unit} > 30 {unit}"


def test_a_load_exactly_at_a_lower_threshold_is_not_a_contact():
    # Franka flags a contact when a threshold is exceeded, not reached.
    lower_torque = np.array(ROS2.lower_torque_thresholds)
    lower_force = np.array(ROS2.lower_force_thresholds)
    assert not exceeds_lower(lower_torque, np.zeros(6), ROS2)
    assert not exceeds_lower(np.zeros(7), lower_force, ROS2)
    assert exceeds_lower(np.nextafter(lower_torque, np.inf), np.zeros(6), ROS2)
    assert exceeds_lower(np.zeros(7), -np.nextafter(lower_force, np.inf), ROS2)
