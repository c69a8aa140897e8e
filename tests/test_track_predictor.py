"""TrackPredictor's own logic, with a scripted estimator: when it asks, what it publishes.

The estimator is a stand-in that records every track it is given, so the checks are
about the predictor's rules (min points, one question per new track, the busy skip
under a one-at-a-time latency, crossings already in the past), not about any filter.
"""

from __future__ import annotations

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from drake_catch.contracts import Detection, InterceptEstimate, NoEstimate, Sensor, Track
from drake_catch.prediction.track_predictor import TrackPredictor
from drake_catch.scenario import PredictorConfig

CHECK_PERIOD_S = 1.0 / 200.0


def detections(n: int) -> Track:
    return Track(tuple(Detection(0.01 * i, (0.0, 1.0, 4.0 - 0.1 * i), Sensor.CAMERA)
                       for i in range(n)))


class ScriptedEstimator:
    """Answers (point, arrival) for every track, and remembers each one it saw."""

    def __init__(self, arrival_s: float = 1.0, answer=True):
        self.seen: list[int] = []
        self._arrival_s = arrival_s
        self._answer = answer

    def __call__(self, track: Track):
        self.seen.append(len(track.detections))
        if not self._answer:
            return None
        return (0.01 * len(track.detections), 0.3), self._arrival_s


def predictor_with(estimator, preset="fixed", fixed_s=0.0, min_points=4, policy=None):
    config = PredictorConfig(name="ekf", min_points=min_points)
    config.latency.preset = preset
    config.latency.fixed_s = fixed_s
    predictor = TrackPredictor("test", config, estimator, policy)
    simulator = Simulator(predictor)
    context = simulator.get_mutable_context()
    predictor.GetInputPort("track").FixValue(context, Track())
    return predictor, simulator, context


def feed(predictor, simulator, context, schedule, until_s):
    """Advances to `until_s`, switching the track input at the times in `schedule`."""
    for t, track in schedule:
        if t > context.get_time():
            simulator.AdvanceTo(t)
        predictor.GetInputPort("track").FixValue(context, track)
    simulator.AdvanceTo(until_s)


def intercept(predictor, context):
    return predictor.GetOutputPort("intercept").Eval(context)


def test_nothing_is_asked_or_published_below_min_points():
    estimator = ScriptedEstimator()
    predictor, simulator, context = predictor_with(estimator)
    feed(predictor, simulator, context, [(0.0, detections(3))], 0.1)
    assert estimator.seen == []
    assert isinstance(intercept(predictor, context), NoEstimate)
    feed(predictor, simulator, context, [(0.1, detections(4))], 0.2)
    assert estimator.seen == [4]
    assert intercept(predictor, context).point_m == (0.04, 0.3)


def test_the_estimator_is_asked_once_per_new_track_not_at_every_check():
    estimator = ScriptedEstimator()
    predictor, simulator, context = predictor_with(estimator)
    # 40 checks with the same 5 detections, then 40 with 6.
    feed(predictor, simulator, context, [(0.0, detections(5)), (0.2, detections(6))], 0.4)
    assert estimator.seen == [5, 6]
    assert predictor.publisher_state(context).cycles == 2


def test_a_fixed_latency_delays_the_estimate_by_exactly_that():
    estimator = ScriptedEstimator()
    predictor, simulator, context = predictor_with(estimator, fixed_s=0.05)
    feed(predictor, simulator, context, [(0.0, detections(4))], 0.049)
    assert isinstance(intercept(predictor, context), NoEstimate)
    simulator.AdvanceTo(0.0501)
    estimate = intercept(predictor, context)
    assert isinstance(estimate, InterceptEstimate)
    assert estimate.computed_time_s == 0.0
    assert estimate.available_time_s == pytest.approx(0.05)


def test_a_busy_pipeline_skips_new_tracks_and_then_estimates_the_newest():
    # The paper's preset: 128-176 ms per estimate, one at a time. Tracks of 4 to 9
    # detections come every 20 ms from t = 0; the first estimate (4 points) is in
    # flight until at least 128 ms, so 5-9 arrive while it is busy and only the newest
    # one there at the next free check is asked about.
    estimator = ScriptedEstimator()
    predictor, simulator, context = predictor_with(estimator, preset="paper")
    schedule = [(0.02 * i, detections(4 + i)) for i in range(6)]
    feed(predictor, simulator, context, schedule, 0.5)
    assert estimator.seen == [4, 9]
    first, second = (e for e in predictor.publisher_state(context).pending)
    assert 0.128 <= first.available_time_s <= 0.176
    assert second.computed_time_s == pytest.approx(
        np.ceil(first.available_time_s / CHECK_PERIOD_S - 1e-9) * CHECK_PERIOD_S)


def test_a_crossing_predicted_in_the_past_is_not_published():
    estimator = ScriptedEstimator(arrival_s=0.05)
    predictor, simulator, context = predictor_with(estimator)
    feed(predictor, simulator, context, [(0.1, detections(4))], 0.3)
    assert estimator.seen == [4]
    assert isinstance(intercept(predictor, context), NoEstimate)
    assert predictor.publisher_state(context).cycles == 0


class NeverPolicy:
    """Holds every prediction back, counting how often it is asked."""

    def __init__(self):
        self.asked_at: list[float] = []

    def should_publish(self, point_m, arrival_time_s, std_m, now_s, published_before):
        self.asked_at.append(now_s)
        return False


def test_a_held_back_prediction_is_asked_about_until_its_crossing_passes():
    # A prediction made at t = 0 for a crossing at 0.1 s, held back by the policy: it
    # is asked about at every 5 ms check before 0.1 s (0 to 95 ms: 20), and never after.
    policy = NeverPolicy()
    estimator = ScriptedEstimator(arrival_s=0.1)
    predictor, simulator, context = predictor_with(estimator, policy=policy)
    feed(predictor, simulator, context, [(0.0, detections(4))], 0.3)
    assert estimator.seen == [4]
    assert len(policy.asked_at) == 20 and max(policy.asked_at) < 0.1
    assert isinstance(intercept(predictor, context), NoEstimate)


def test_an_estimator_without_an_answer_publishes_nothing():
    estimator = ScriptedEstimator(answer=False)
    predictor, simulator, context = predictor_with(estimator)
    feed(predictor, simulator, context, [(0.0, detections(4)), (0.1, detections(5))], 0.2)
    assert estimator.seen == [4, 5]
    assert isinstance(intercept(predictor, context), NoEstimate)


def test_the_measured_preset_takes_our_chains_3_to_4_ms_and_keeps_up_with_the_camera():
    # Preset "measured" (the README's 98.5 % runs on it): 2.9-4.0 ms per estimate, one at
    # a time. A new track every 10 ms is never skipped, and each estimate is published
    # the preset's 2.9-4.0 ms after the check that computed it (checks every 5 ms).
    estimator = ScriptedEstimator()
    predictor, simulator, context = predictor_with(estimator, preset="measured")
    published = {}
    for i in range(10):
        predictor.GetInputPort("track").FixValue(context, detections(4 + i))
        for step in range(1, 11):  # look every millisecond until the next track
            simulator.AdvanceTo(0.01 * i + 0.001 * step)
            estimate = intercept(predictor, context)
            if isinstance(estimate, InterceptEstimate):
                published.setdefault(estimate.computed_time_s, estimate.available_time_s)
    assert estimator.seen == list(range(4, 14))
    delays = [available - computed for computed, available in published.items()]
    assert len(delays) == 10
    assert all(0.0029 - 1e-12 <= d <= 0.0040 + 1e-12 for d in delays), delays
    assert len({round(d, 9) for d in delays}) > 1  # drawn, not fixed
