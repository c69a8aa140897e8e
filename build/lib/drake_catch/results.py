"""The record of one simulated throw: the judge's outcome plus what perception saw."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from drake_catch.contracts import InterceptEstimate, Sensor, Track
from drake_catch.judge import JudgeState, ThrowOutcome


@dataclass(frozen=True)
class PerceptionSummary:
    """Detections per sensor in the final track, and the final prediction's error."""

    detections_camera: int
    detections_radar: int
    final_intercept_xy_m: tuple[float, float] | None
    # Distance from the final published point to the true plane crossing [m].
    final_intercept_error_m: float | None
    final_estimate_time_s: float | None
    # The optional side camera's (perception.side_camera).
    detections_side_camera: int = 0


@dataclass(frozen=True)
class ThrowResult:
    outcome: ThrowOutcome
    perception: PerceptionSummary

    def as_dict(self) -> dict:
        return {**asdict(self.outcome), **asdict(self.perception)}


def summarise_perception(track: Track, estimate, judge_state: JudgeState) -> PerceptionSummary:
    counts = {sensor: 0 for sensor in Sensor}
    for detection in track.detections:
        counts[detection.sensor] += 1
    point = error = computed = None
    if isinstance(estimate, InterceptEstimate):
        point, computed = estimate.point_m, estimate.computed_time_s
        if judge_state.crossing_piglet_xy_m is not None:
            error = math.dist(point, judge_state.crossing_piglet_xy_m)
    return PerceptionSummary(detections_camera=counts[Sensor.CAMERA],
                             detections_radar=counts[Sensor.RADAR],
                             final_intercept_xy_m=point, final_intercept_error_m=error,
                             final_estimate_time_s=computed,
                             detections_side_camera=counts[Sensor.SIDE_CAMERA])
