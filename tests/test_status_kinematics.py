"""The arm's poses from the robot's status equal the simulated plant's at the same joints."""

import numpy as np
import pytest
from drake import lcmt_panda_status

from drake_catch.control.home_pose import make_robot_plant
from drake_catch.hardware.status_kinematics import StatusKinematics
from drake_catch.world.models import BASKET_CENTER_FRAME


def status(q) -> lcmt_panda_status:
    message = lcmt_panda_status()
    message.num_joints = len(q)
    message.joint_position = list(q)
    return message


def test_the_basket_pose_from_a_status_is_the_cells(default_cell):
    # The cell's plant (the station's) at random joints, against forward kinematics of a
    # status carrying them on the controller's arm model (the catcher's).
    cell = default_cell
    plant = cell.plant
    context = plant.CreateDefaultContext()
    panda = plant.GetModelInstanceByName("panda")
    robot_plant, _ = make_robot_plant()
    kinematics = StatusKinematics(robot_plant, cell.q_home)
    kinematics_context = kinematics.CreateDefaultContext()
    basket = robot_plant.GetFrameByName(BASKET_CENTER_FRAME).body()
    rng = np.random.default_rng(2)
    lower, upper = robot_plant.GetPositionLowerLimits(), robot_plant.GetPositionUpperLimits()
    for _ in range(5):
        q = rng.uniform(lower, upper)
        plant.SetPositions(context, panda, q)
        kinematics.GetInputPort("panda_status").FixValue(kinematics_context, status(q))
        poses = kinematics.GetOutputPort("body_poses").Eval(kinematics_context)
        station = plant.EvalBodyPoseInWorld(context, plant.GetBodyByName(basket.name()))
        np.testing.assert_allclose(poses[int(basket.index())].GetAsMatrix4(),
                                   station.GetAsMatrix4(), atol=1e-12)
        assert kinematics.GetOutputPort("status_ok").Eval(kinematics_context)


@pytest.mark.parametrize("q", [[0.1] * 6, [0.1] * 6 + [float("nan")]])
def test_a_status_that_is_not_the_arm_gives_home_and_says_so(q):
    robot_plant, _ = make_robot_plant()
    q_home = np.array([0.0, -0.5, 0.0, -2.2, 0.0, 1.8, 0.8])
    kinematics = StatusKinematics(robot_plant, q_home)
    context = kinematics.CreateDefaultContext()
    kinematics.GetInputPort("panda_status").FixValue(context, status(q))
    assert not kinematics.GetOutputPort("status_ok").Eval(context)
    home = robot_plant.CreateDefaultContext()
    robot_plant.SetPositions(home, q_home)
    frame = robot_plant.GetFrameByName(BASKET_CENTER_FRAME)
    body = frame.body()
    np.testing.assert_allclose(
        kinematics.GetOutputPort("body_poses").Eval(context)[int(body.index())].translation(),
        robot_plant.EvalBodyPoseInWorld(home, body).translation(), atol=1e-15)
