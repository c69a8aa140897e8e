"""TrackCollector: the detections of every localiser, gathered into one Track per throw.

It samples its detection inputs periodically and appends each new detection (a capture
time not seen before on that input) in capture-time order, since sensors deliver with
different latencies. A gap of `new_track_gap_s` without detections starts a new track.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from drake_catch.contracts import Detection, NoDetection, Sensor, Track
from drake_catch.scenario import PerceptionConfig


@dataclass(frozen=True)
class _TrackState:
    track: Track = Track()
    last_capture_s: tuple[float, ...] = ()
    finished: tuple[Track, ...] = ()

    def __deepcopy__(self, memo) -> _TrackState:
        return self


def insert_in_time_order(track: Track, detection: Detection) -> Track:
    """The track with `detection` inserted by capture time (stable for equal times)."""
    detections = list(track.detections)
    index = len(detections)
    while index > 0 and detections[index - 1].capture_time_s > detection.capture_time_s:
        index -= 1
    detections.insert(index, detection)
    return Track(tuple(detections))


class TrackCollector(LeafSystem):
    """Inputs `<name>_detection` per localiser; output `track`."""

    def __init__(self, sensors: list[Sensor], config: PerceptionConfig):
        super().__init__()
        self._gap_s = config.new_track_gap_s
        self._inputs = [
            self.DeclareAbstractInputPort(f"{sensor.value}_detection",
                                          AbstractValue.Make(NoDetection(0.0, sensor)))
            for sensor in sensors]
        self._state = self.DeclareAbstractState(AbstractValue.Make(
            _TrackState(last_capture_s=(-1.0,) * len(sensors))))
        self.DeclarePeriodicUnrestrictedUpdateEvent(1.0 / config.track_rate_hz, 0.0, self._update)
        self.DeclareAbstractOutputPort(
            "track", lambda: AbstractValue.Make(Track()),
            lambda context, output: output.set_value(
                context.get_abstract_state(self._state).get_value().track))

    def _update(self, context, state) -> None:
        s = context.get_abstract_state(self._state).get_value()
        track, last, finished = s.track, list(s.last_capture_s), s.finished
        changed = False
        for i, port in enumerate(self._inputs):
            value = port.Eval(context)
            if not isinstance(value, Detection) or value.capture_time_s <= last[i]:
                continue
            last[i] = value.capture_time_s
            newest = track.detections[-1].capture_time_s if track.detections else None
            if newest is not None and value.capture_time_s - newest > self._gap_s:
                track, finished = Track(), (*finished, track)
            track = insert_in_time_order(track, value)
            changed = True
        if changed:
            state.get_mutable_abstract_state(self._state).set_value(
                replace(s, track=track, last_capture_s=tuple(last), finished=finished))

    def all_tracks(self, context) -> tuple[Track, ...]:
        """Every track so far, the current one last."""
        s = context.get_abstract_state(self._state).get_value()
        return (*s.finished, s.track)
