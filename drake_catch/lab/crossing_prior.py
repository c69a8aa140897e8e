"""Where a lab's throws cross the interception plane, measured through its sensors (ours).

A thrower aims at the basket and scatters about the aim; before a throw's first
detections that scatter is all the catcher can know about where it will cross. Each
recorded throw's EKF estimate from its whole track (a few centimetres off, against a
scatter of about ten) is taken for its crossing, and their mean and spread per axis are
the prior that `predictor.ekf.crossing_prior_*` combines with every estimate
(prediction/ekf.py, with_crossing_prior). The estimates' own error widens the spread a
little: the prior errs toward trusting the filter.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from drake_catch.contracts import Track
from drake_catch.prediction.ekf import DragEkf
from drake_catch.scenario import EkfConfig

# Throws the prior needs at the least: a spread from fewer says little.
MIN_PRIOR_THROWS = 5


@dataclass(frozen=True)
class CrossingPrior:
    """The mean crossing (X, Y) and its 1-sigma per axis [m], from `throws` throws."""

    mean_xy_m: tuple[float, float]
    std_xy_m: tuple[float, float]
    throws: int

    def apply(self, config: EkfConfig) -> EkfConfig:
        """The EKF config with this prior set (a copy)."""
        return replace(config, crossing_prior_mean_xy_m=list(self.mean_xy_m),
                       crossing_prior_std_xy_m=list(self.std_xy_m))


def measure_crossing_prior(tracks: list[Track], config: EkfConfig, nominal_drag_per_m: float,
                           min_points: int) -> CrossingPrior:
    """The prior from recorded tracks: each one's whole-track EKF crossing, pooled.

    `config` is the filter the estimates come from (the identified one; a prior it has is
    set aside); ValueError if fewer than MIN_PRIOR_THROWS tracks give a crossing.
    """
    ekf = DragEkf(replace(config, crossing_prior_mean_xy_m=None, crossing_prior_std_xy_m=None),
                  nominal_drag_per_m)
    crossings = []
    for track in tracks:
        prediction = ekf.intercept(track, min_points)
        if prediction is not None and np.all(np.isfinite(prediction.point_m)):
            crossings.append(prediction.point_m)
    if len(crossings) < MIN_PRIOR_THROWS:
        raise ValueError(f"only {len(crossings)} of {len(tracks)} throws gave a crossing; "
                         f"the prior needs at least {MIN_PRIOR_THROWS}")
    points = np.array(crossings)
    mean, std = points.mean(axis=0), points.std(axis=0, ddof=1)
    return CrossingPrior((float(mean[0]), float(mean[1])), (float(std[0]), float(std[1])),
                         len(crossings))
