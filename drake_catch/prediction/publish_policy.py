"""PublishPolicy: when an uncertain prediction is worth sending to the arm (ours).

A prediction that carries its 1-sigma is published when it is known well enough
(sigma <= `publish_intercept_std_m`), or, under the "deadline" policy, as soon as the
arm must start moving to arrive in time: the time left before arrival, less the
predictor's latency and the time the velocity controller needs from home to the point
(Franka's 1.7 m/s, 13 m/s^2), falls below a margin, and sigma is under
`deadline_max_std_m` (an estimate less certain than that would send the arm astray more
often than staying home). Once one estimate is out, every later one within
`deadline_max_std_m` refines the goal. The "sigma" policy publishes only below the
threshold (the earlier behaviour). Predictions without a sigma are always published.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from drake_catch.scenario import EkfConfig

# The arm's travel time [s] from a start to a goal (X, Y) [m] to within a tolerance [m]:
# the velocity controller's own law (control.velocity_controller.time_to_reach_s),
# handed in by the cell, so that prediction does not depend on control.
TravelTime = Callable[[np.ndarray, np.ndarray, float], float]


@dataclass(frozen=True)
class PublishPolicy:
    """The rule, with what it needs to know about the arm and the predictor."""

    config: EkfConfig
    travel_time_s: TravelTime
    home_xy_m: tuple[float, float]
    latency_s: float  # the predictor's (worst-case) compute latency
    # The arm's travel time per point: a held prediction is asked again at every check.
    _travel_s: dict = field(default_factory=dict, init=False, compare=False, repr=False)

    def should_publish(self, point_m, arrival_time_s: float, std_m: float | None,
                       now_s: float, published_before: bool) -> bool:
        if std_m is None:
            return True
        if not math.isfinite(std_m):
            return False
        if std_m <= self.config.publish_intercept_std_m:
            return True
        if self.config.publish_policy == "sigma" or std_m > self.config.deadline_max_std_m:
            return False
        if published_before:
            return True
        key = (float(point_m[0]), float(point_m[1]))
        if key not in self._travel_s:
            self._travel_s[key] = self.travel_time_s(
                np.asarray(self.home_xy_m, dtype=float), np.asarray(key),
                self.config.arrival_tolerance_m)
        travel = self._travel_s[key]
        slack = arrival_time_s - now_s - self.latency_s - travel
        return slack <= self.config.deadline_margin_s
