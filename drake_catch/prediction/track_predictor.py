"""TrackPredictor: the base of every predictor that works from the Track.

It checks its `track` input periodically; when the track holds new detections, at
least `min_points` of them, and the pipeline is not busy (latency preset), it asks its
estimator for an interception point and publishes it with the modelled latency.
"""

from __future__ import annotations

from collections.abc import Callable

from pydrake.common.value import AbstractValue

from drake_catch.contracts import Track
from drake_catch.prediction.publisher import InterceptPublisher
from drake_catch.scenario import PredictorConfig

# A track in; ((X, Y) on the plane, arrival time) out, or None when there is no answer.
Estimator = Callable[[Track], "tuple[tuple[float, float], float] | None"]


class TrackPredictor(InterceptPublisher):
    """Input `track`; output `intercept`, from the given estimator."""

    def __init__(self, name: str, config: PredictorConfig, estimator: Estimator,
                 check_rate_hz: float = 200.0):
        super().__init__(name, config.latency)
        self.estimate = estimator
        self._min_points = config.min_points
        self._track = self.DeclareAbstractInputPort("track", AbstractValue.Make(Track()))
        self._used = self.DeclareAbstractState(AbstractValue.Make(0))
        self.DeclarePeriodicUnrestrictedUpdateEvent(1.0 / check_rate_hz, 0.0, self._update)

    def _update(self, context, state) -> None:
        track = self._track.Eval(context)
        n = len(track.detections)
        used = context.get_abstract_state(self._used).get_value()
        if n < self._min_points or n == used or self.busy(context):
            return
        state.get_mutable_abstract_state(self._used).set_value(n)
        result = self.estimate(track)
        # A crossing predicted in the past says nothing about this flight any more.
        if result is not None and result[1] > context.get_time():
            self.publish(context, state, result[0], result[1])
