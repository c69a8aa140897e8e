"""OraclePredictor: the true intercept, its latency and rate, and its freezing on contact."""

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity
from pydrake.systems.analysis import Simulator

from drake_catch.contracts import InterceptEstimate, NoEstimate
from drake_catch.frames import X_WP, paper_to_world_vector
from drake_catch.prediction.oracle import OraclePredictor
from drake_catch.prediction.publisher import latest_available
from drake_catch.scenario import LatencyConfig, PredictorConfig

INSTANT = LatencyConfig(preset="fixed", fixed_s=0.0)

BODY = 1  # index of the flying body in the fixed input lists


def _run(config, p_P, v_P, k=0.0, until_s=0.0015):
    oracle = OraclePredictor(config, BODY, k)
    simulator = Simulator(oracle)
    context = simulator.get_mutable_context()
    poses = [RigidTransform(), X_WP @ RigidTransform(p_P)]
    velocities = [SpatialVelocity(), SpatialVelocity(w=[0, 0, 0], v=paper_to_world_vector(v_P))]
    oracle.GetInputPort("body_poses").FixValue(context, poses)
    oracle.GetInputPort("body_spatial_velocities").FixValue(context, velocities)
    oracle.GetInputPort("piglet_contact").FixValue(context, [0.0])
    simulator.AdvanceTo(until_s)
    return oracle, context


def test_drag_free_intercept_is_analytic():
    p0, v0 = np.array([0.05, 0.4, 6.3]), np.array([0.1, 5.5, -7.2])
    oracle, context = _run(PredictorConfig(latency=INSTANT), p0, v0)
    estimate = oracle.GetOutputPort("intercept").Eval(context)
    assert isinstance(estimate, InterceptEstimate)
    # The inputs are fixed, so every update sees the same state, computed at t = 0.001.
    t = (6.3 + 0.4) / 7.2
    expected = (0.05 + 0.1 * t, 0.4 + 5.5 * t - 0.5 * 9.81 * t * t)
    assert estimate.point_m == pytest.approx(expected, abs=1e-9)
    assert estimate.arrival_time_s - estimate.computed_time_s == pytest.approx(t, abs=1e-9)
    assert estimate.predictor == "oracle"


def test_latency_delays_availability():
    config = PredictorConfig(latency=LatencyConfig(preset="fixed", fixed_s=0.05), rate_hz=100.0)
    p0, v0 = np.array([0.0, 0.4, 6.3]), np.array([0.0, 5.5, -7.2])
    oracle, context = _run(config, p0, v0, until_s=0.049)
    assert isinstance(oracle.GetOutputPort("intercept").Eval(context), NoEstimate)
    oracle, context = _run(config, p0, v0, until_s=0.055)
    estimate = oracle.GetOutputPort("intercept").Eval(context)
    assert estimate.computed_time_s == 0.0 and estimate.available_time_s == 0.05
    # Updates every 10 ms: at 62.5 ms the newest arrived one was computed at 10 ms.
    oracle, context = _run(config, p0, v0, until_s=0.0625)
    estimate = oracle.GetOutputPort("intercept").Eval(context)
    assert estimate.computed_time_s == pytest.approx(0.01)


def test_bias_offsets_the_point():
    p0, v0 = np.array([0.0, 0.4, 6.3]), np.array([0.0, 5.5, -7.2])
    plain = _run(PredictorConfig(latency=INSTANT), p0, v0)
    biased = _run(PredictorConfig(latency=INSTANT, bias_xy_m=[0.2, -0.1]), p0, v0)
    a = plain[0].GetOutputPort("intercept").Eval(plain[1]).point_m
    b = biased[0].GetOutputPort("intercept").Eval(biased[1]).point_m
    assert np.allclose(np.subtract(b, a), [0.2, -0.1])


def test_no_estimate_when_flying_away_or_past_the_plane():
    oracle, context = _run(PredictorConfig(latency=INSTANT), [0, 0.4, 6.3], [0, 5, 7.0])
    assert isinstance(oracle.GetOutputPort("intercept").Eval(context), NoEstimate)
    oracle, context = _run(PredictorConfig(latency=INSTANT), [0, 0.4, -0.5], [0, 0, -7.0])
    assert isinstance(oracle.GetOutputPort("intercept").Eval(context), NoEstimate)


def test_latest_available_picks_the_newest_arrived():
    def estimate(t, latency):
        return InterceptEstimate("x", t, t + latency, (t, 0.0), 1.0)
    pending = (estimate(0.0, 0.1), estimate(0.05, 0.1), estimate(0.1, 0.1))
    assert isinstance(latest_available(pending, 0.09), NoEstimate)
    assert latest_available(pending, 0.16).computed_time_s == 0.05


def test_paper_latency_keeps_one_estimate_in_flight():
    config = PredictorConfig(rate_hz=1000.0)  # default latency: the paper's preset
    p0, v0 = np.array([0.0, 0.4, 6.3]), np.array([0.0, 5.5, -7.2])
    oracle, context = _run(config, p0, v0, until_s=0.6)
    state = oracle.publisher_state(context)
    # At 1 kHz with 128-176 ms per estimate, one at a time: 4 to 5 estimates in 0.6 s.
    assert 4 <= state.cycles <= 5
    latencies = [e.available_time_s - e.computed_time_s for e in state.pending]
    assert all(0.128 <= x <= 0.176 for x in latencies)


def test_the_oracle_freezes_its_last_estimate_once_piglet_touches_anything():
    # In flight it follows the toy; after the first contact (a bounce off the rim turns
    # the velocity) it publishes nothing new: the basket keeps the last free-flight goal.
    p0, v0 = np.array([0.05, 0.4, 6.3]), np.array([0.1, 5.5, -7.2])
    oracle, context = _run(PredictorConfig(latency=INSTANT, rate_hz=1000.0), p0, v0,
                           until_s=0.0105)
    before = oracle.GetOutputPort("intercept").Eval(context)
    assert isinstance(before, InterceptEstimate)
    cycles = oracle.publisher_state(context).cycles
    bounced = [SpatialVelocity(), SpatialVelocity(w=[0, 0, 0],
                                                  v=paper_to_world_vector([1.5, 3.0, -4.0]))]
    oracle.GetInputPort("body_spatial_velocities").FixValue(context, bounced)
    oracle.GetInputPort("piglet_contact").FixValue(context, [1.0])
    simulator = Simulator(oracle, context)
    simulator.AdvanceTo(0.05)
    after = oracle.GetOutputPort("intercept").Eval(context)
    assert after == before and oracle.publisher_state(context).done
    assert oracle.publisher_state(context).cycles == cycles
    # Without the contact flag the same bounced state would move the goal.
    moved, moved_context = _run(PredictorConfig(latency=INSTANT, rate_hz=1000.0), p0,
                                [1.5, 3.0, -4.0], until_s=0.0105)
    assert moved.GetOutputPort("intercept").Eval(moved_context).point_m != before.point_m
