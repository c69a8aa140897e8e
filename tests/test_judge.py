"""CatchJudge decisions on fixed inputs: at rest in the basket, on the floor, moving."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.math import SpatialVelocity
from pydrake.systems.analysis import Simulator

from drake_catch.contracts import NoEstimate
from drake_catch.judge import BASKET_DEPTH_M, BASKET_INNER_RADIUS_M, CatchJudge, in_basket
from drake_catch.scenario import JudgeConfig

PIGLET, BASKET = 1, 2
X_WC = RigidTransform(RotationMatrix.MakeYRotation(0.6), [0.6, 0.0, 1.4])


def run_judge(p_C, v_piglet=(0, 0, 0), v_basket=(0, 0, 0), until_s=1.0, config=None):
    config = config or JudgeConfig(timeout_s=0.8)
    judge = CatchJudge(config, PIGLET, BASKET, RigidTransform(), np.ones(7), 0.001, 0.0)
    simulator = Simulator(judge)
    simulator.set_monitor(judge.monitor)
    context = simulator.get_mutable_context()
    poses = [RigidTransform(), RigidTransform(X_WC @ np.asarray(p_C, dtype=float)), X_WC]
    velocities = [SpatialVelocity(),
                  SpatialVelocity(w=[0, 0, 0], v=v_piglet),
                  SpatialVelocity(w=[0, 0, 0], v=v_basket)]
    judge.GetInputPort("body_poses").FixValue(context, poses)
    judge.GetInputPort("body_spatial_velocities").FixValue(context, velocities)
    judge.GetInputPort("panda_state").FixValue(context, np.zeros(14))
    judge.GetInputPort("intercept").FixValue(context, NoEstimate())
    judge.GetInputPort("piglet_contact").FixValue(context, [0.0])
    simulator.AdvanceTo(until_s)
    return judge.outcome(context)


def test_in_basket_geometry():
    assert in_basket(np.array([0.0, 0.0, -0.05]))
    assert in_basket(np.array([BASKET_INNER_RADIUS_M - 1e-3, 0.0, -0.01]))
    assert not in_basket(np.array([BASKET_INNER_RADIUS_M + 1e-3, 0.0, -0.01]))
    assert not in_basket(np.array([0.0, 0.0, -BASKET_DEPTH_M - 1e-3]))
    assert not in_basket(np.array([0.0, 0.0, 0.1]))


def test_at_rest_in_the_basket_for_0_3_s_is_caught():
    outcome = run_judge([0.0, 0.01, -0.05])
    assert outcome.caught and outcome.outcome == "caught"
    assert outcome.decided_time_s == pytest.approx(0.3, abs=1.5e-3)


def test_at_rest_relative_to_a_moving_basket_is_caught():
    outcome = run_judge([0.0, 0.0, -0.05], v_piglet=(0.5, 0, 0), v_basket=(0.5, 0, 0))
    assert outcome.caught


def test_rattling_in_the_basket_is_not_at_rest():
    outcome = run_judge([0.0, 0.0, -0.05], v_piglet=(0, 0, 1.0))
    assert not outcome.caught and outcome.outcome == "timeout"
    assert outcome.decided_time_s == pytest.approx(0.8, abs=1.5e-3)


def test_near_the_floor_is_missed_at_once():
    judge_floor = JudgeConfig(floor_height_m=2.0)  # Piglet is 1.65 m up here
    outcome = run_judge([0.0, 0.3, 0.3], config=judge_floor)
    assert outcome.outcome == "floor" and outcome.decided_time_s == 0.0
