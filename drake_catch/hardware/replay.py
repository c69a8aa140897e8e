"""Recorded sensor streams on the sensor models' own ports, for the catcher to run on.

`CameraReplay` serves recorded `CameraFrame`s on a `frame` port as the camera model does
(each frame once its capture time plus the capture latency has passed, `NoFrame`
before the first), and `RadarReplay` serves recorded `RadarFrame`s on a `radar_frame`
port as the radar model does (from its capture time on). Either can stand where the
simulated sensor stands: the localisers downstream cannot tell.
"""

from __future__ import annotations

import bisect
from collections.abc import Sequence

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from drake_catch.contracts import CameraFrame, NoFrame, RadarFrame

# Frames are due at a time that is a sum of floats: a frame due within this of the
# current time is delivered [s].
_DUE_TOLERANCE_S = 1e-9


class _Replay(LeafSystem):
    """The newest recorded value due by the context's time."""

    def __init__(self, port: str, values: Sequence, due_s: Sequence[float], before):
        super().__init__()
        order = sorted(range(len(values)), key=lambda k: due_s[k])
        self._values = [values[k] for k in order]
        self._due_s = [due_s[k] for k in order]
        self._before = before
        self.DeclareAbstractOutputPort(port, lambda: AbstractValue.Make(before), self._calc,
                                       {self.time_ticket()})

    def _calc(self, context, output) -> None:
        k = bisect.bisect_right(self._due_s, context.get_time() + _DUE_TOLERANCE_S)
        output.set_value(self._values[k - 1] if k else self._before)


class CameraReplay(_Replay):
    """Recorded camera frames on `frame`, each delivered `latency_s` after its capture."""

    def __init__(self, frames: Sequence[CameraFrame], latency_s: float = 0.0):
        super().__init__("frame", list(frames),
                         [f.capture_time_s + latency_s for f in frames], NoFrame())


class RadarReplay(_Replay):
    """Recorded radar frames on `radar_frame`, each from its capture time on."""

    def __init__(self, frames: Sequence[RadarFrame]):
        super().__init__("radar_frame", list(frames), [f.capture_time_s for f in frames],
                         RadarFrame(-1.0, -1))
