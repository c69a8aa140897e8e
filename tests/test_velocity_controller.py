"""The paper's velocity controller: per-axis distance, saturation, limits."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.analysis import Simulator

from drake_catch.contracts import InterceptEstimate, NoEstimate
from drake_catch.control.velocity_controller import (
    VelocityController,
    clip_norm,
    plane_velocity_command,
)
from drake_catch.frames import paper_to_world_vector, plane_point_to_world, world_to_paper_vector
from drake_catch.scenario import ControllerConfig

CONFIG = ControllerConfig()


def test_proportional_inside_saturation():
    v = plane_velocity_command(np.array([0.0, 0.3, -0.4]), np.array([0.01, 0.29]), CONFIG)
    assert np.allclose(v, [0.01 * CONFIG.gain_per_s, -0.01 * CONFIG.gain_per_s, 0.0])


def test_saturates_per_axis_then_in_norm():
    far = plane_velocity_command(np.array([0.0, 0.3, -0.4]), np.array([1.0, 0.3]), CONFIG)
    assert np.allclose(far, [1.7, 0, 0])
    diagonal = plane_velocity_command(np.array([0.0, 0.3, -0.4]), np.array([1.0, 1.3]), CONFIG)
    assert np.linalg.norm(diagonal) == pytest.approx(1.7)
    assert diagonal[0] == pytest.approx(diagonal[1])
    # Off the plane in depth: pulled back onto it.
    back = plane_velocity_command(np.array([0.0, 0.3, -0.35]), np.array([0.0, 0.3]), CONFIG)
    assert back[2] < 0


def test_clip_norm():
    assert np.allclose(clip_norm(np.array([3.0, 4.0]), 1.0), [0.6, 0.8])
    assert np.allclose(clip_norm(np.array([0.3, 0.4]), 1.0), [0.3, 0.4])


def _controller_after(estimate, steps, basket_xy=(0.0, 0.3)):
    home = np.array([0.0, 0.3])
    controller = VelocityController(CONFIG, 0, RigidTransform(), home, RotationMatrix())
    simulator = Simulator(controller)
    context = simulator.get_mutable_context()
    controller.GetInputPort("intercept").FixValue(context, estimate)
    controller.GetInputPort("body_poses").FixValue(
        context, [RigidTransform(plane_point_to_world(np.array(basket_xy)))])
    simulator.AdvanceTo(steps / CONFIG.rate_hz + 1e-9)
    return controller, context


def test_holds_home_without_an_estimate():
    controller, context = _controller_after(NoEstimate(), 5)
    assert np.allclose(controller.GetOutputPort("V_WC_desired").Eval(context), 0.0)
    assert np.allclose(controller.goal_xy(context), [0.0, 0.3])


def test_acceleration_limit_ramps_the_command():
    goal = InterceptEstimate("test", 0.0, 0.0, (0.5, 0.3), 1.0)
    for steps in (1, 10, 100, 200):
        controller, context = _controller_after(goal, steps)
        v_W = controller.GetOutputPort("V_WC_desired").Eval(context)[3:]
        # Updates at t = 0, 1, ..., steps ms: steps + 1 of them.
        expected = min(CONFIG.max_acceleration_m_s2 * (steps + 1) / CONFIG.rate_hz, 1.7)
        # The basket does not move here, so the command ramps at 13 m/s^2 up to 1.7 m/s.
        assert np.linalg.norm(v_W) == pytest.approx(expected, rel=0.02)
        assert world_to_paper_vector(v_W)[0] > 0
    assert np.allclose(paper_to_world_vector([1, 0, 0]), [0, 1, 0])
