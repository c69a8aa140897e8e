"""The cell's control step: the paper's velocity controller, Drake's diff IK, the joints.

`plan_arm` gives the controller's own model of the arm (the rigid cup, padded like the
real one) and the home posture the plant starts in; `add_arm_control` wires the goal
port through the velocity controller (1 kHz), differential IK and an inverse-dynamics
joint controller to the Panda's actuation, within its torque limits.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.math import RotationMatrix
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.controllers import InverseDynamicsController
from pydrake.systems.framework import DiagramBuilder, OutputPort
from pydrake.systems.primitives import Saturation

from drake_catch.control.diff_ik import DifferentialIkCommander
from drake_catch.control.home_pose import basket_pose_at, make_robot_plant, solve_home_posture
from drake_catch.control.reach import reach_table
from drake_catch.control.velocity_controller import VelocityController, travel_time_model
from drake_catch.scenario import Scenario
from drake_catch.world.cell_world import CellWorld
from drake_catch.world.models import BASKET_CENTER_FRAME


@dataclass
class ArmModel:
    """The controller's model of the arm, and where it waits."""

    plant: MultibodyPlant  # the Panda with the rigid cup (padded like the real one)
    q_home: np.ndarray
    home_xy_m: np.ndarray
    R_WC_home: RotationMatrix  # the basket centre's orientation at home


def plan_arm(scenario: Scenario) -> ArmModel:
    """The home posture from IK for the scenario's home, tilt, posture and cup."""
    robot = scenario.robot
    home_xy = np.asarray(robot.home_xy_m, dtype=float)
    q_home = np.array(solve_home_posture(
        float(home_xy[0]), float(home_xy[1]), robot.basket_tilt_deg, robot.posture,
        scenario.diff_ik.free_basket_spin, scenario.diff_ik.velocity_limit_fraction,
        robot.basket_mount.pad))
    robot_plant, _ = make_robot_plant(robot.basket_mount.pad)
    return ArmModel(plant=robot_plant, q_home=q_home, home_xy_m=home_xy,
                    R_WC_home=basket_pose_at(robot_plant, q_home).rotation())


def arm_travel_time_model(scenario: Scenario, arm: ArmModel):
    """The travel time the deadline assumes: the controller's law, capped by `deadline_reach`.

    "joints" caps each move's speed and acceleration at the joints' reach from home.
    """
    if scenario.predictor.ekf.deadline_reach == "cartesian":
        return travel_time_model(scenario.controller)
    velocity_limits = (scenario.diff_ik.velocity_limit_fraction
                       * arm.plant.GetVelocityUpperLimits())
    return travel_time_model(scenario.controller, reach_table(
        arm.plant, arm.q_home, velocity_limits, scenario.diff_ik.free_basket_spin))


def add_arm_control(builder: DiagramBuilder, world: CellWorld, arm: ArmModel,
                    goal_port: OutputPort, scenario: Scenario,
                    controller_type: type = VelocityController) -> VelocityController:
    """Goal -> velocity controller -> diff IK -> joint controller -> torque limits -> plant."""
    controller = builder.AddNamedSystem("velocity_controller", controller_type(
        scenario.controller, world.basket.index(), world.X_BC, arm.home_xy_m, arm.R_WC_home))
    builder.Connect(goal_port, controller.GetInputPort("intercept"))
    builder.Connect(world.plant.get_body_poses_output_port(),
                    controller.GetInputPort("body_poses"))
    diff_ik = builder.AddNamedSystem("differential_ik", DifferentialIkCommander(
        arm.plant, BASKET_CENTER_FRAME, scenario.diff_ik, arm.q_home, scenario.controller.rate_hz))
    builder.Connect(controller.GetOutputPort("V_WC_desired"), diff_ik.GetInputPort("V_WC_desired"))
    add_joint_control(builder, world, arm, scenario, diff_ik.GetOutputPort("desired_state"),
                      diff_ik.GetOutputPort("desired_acceleration"))
    return controller


def add_joint_control(builder: DiagramBuilder, world: CellWorld, arm: ArmModel,
                      scenario: Scenario, desired_state: OutputPort,
                      desired_acceleration: OutputPort) -> Saturation:
    """Desired joint state -> inverse dynamics -> torque limits -> the plant's Panda.

    The stand-in for Franka's own joint controller; returns the torque limits, whose
    output is the torque the arm is commanded.
    """
    joints = scenario.joint_control
    wn, zeta = joints.natural_frequency_rad_s, joints.damping_ratio
    n = arm.plant.num_positions()
    joint_controller = builder.AddNamedSystem("joint_controller", InverseDynamicsController(
        arm.plant, kp=np.full(n, wn * wn), ki=np.zeros(n), kd=np.full(n, 2 * zeta * wn),
        has_reference_acceleration=joints.feedforward_acceleration))
    if joints.feedforward_acceleration:
        builder.Connect(desired_acceleration,
                        joint_controller.get_input_port_desired_acceleration())
    panda = world.instances.robot.panda
    plant = world.plant
    effort = np.array([plant.get_joint_actuator(i).effort_limit()
                       for i in plant.GetJointActuatorIndices(panda)])
    torque_limit = builder.AddNamedSystem("torque_limits", Saturation(-effort, effort))
    builder.Connect(plant.get_state_output_port(panda),
                    joint_controller.get_input_port_estimated_state())
    builder.Connect(desired_state, joint_controller.get_input_port_desired_state())
    builder.Connect(joint_controller.get_output_port_control(), torque_limit.get_input_port())
    builder.Connect(torque_limit.get_output_port(), plant.get_actuation_input_port(panda))
    return torque_limit
