"""FrameLocalizer: the base of camera localisers, `frame` in, `detection` out.

The camera's `frame` output depends on time (a frame becomes available after its
latency), so Drake's cache would recompute a localiser at every tick of the systems that
read it. Locating is a pure function of an immutable frame, so the base class locates
each frame once and answers again from a one-entry memo keyed on the frame object.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from drake_catch.contracts import CameraFrame, Detection, NoDetection, NoFrame, Sensor


class FrameLocalizer(LeafSystem):
    """Input `frame` (CameraFrame | OutOfViewFrame | NoFrame); output `detection`.

    Subclasses define `locate(frame) -> Detection | NoDetection`, Piglet's location in one
    frame.
    """

    def __init__(self, sensor: Sensor = Sensor.CAMERA):
        super().__init__()
        self.sensor = sensor
        self._frame = self.DeclareAbstractInputPort("frame", AbstractValue.Make(NoFrame()))
        self._memo: tuple[object, Detection | NoDetection] | None = None
        self.DeclareAbstractOutputPort(
            "detection", lambda: AbstractValue.Make(NoDetection(0.0, sensor)),
            self._calc_detection,
            prerequisites_of_calc={self.input_port_ticket(self._frame.get_index())})

    def _calc_detection(self, context, output) -> None:
        frame = self._frame.Eval(context)
        if self._memo is None or self._memo[0] is not frame:
            # Holding the frame keeps its identity from being reused by another object.
            self._memo = (frame, self.locate(frame))
        output.set_value(self._memo[1])


def unusable_frame(frame) -> NoDetection | None:
    """Why a network cannot look at `frame` (not a frame, or a broken image), or None."""
    if not isinstance(frame, CameraFrame):
        return NoDetection(0.0, Sensor.CAMERA, "no frame")
    colour, depth = frame.colour, frame.depth_m
    if (colour is None or depth is None or colour.ndim != 3 or colour.shape[2] != 3
            or colour.size == 0 or depth.shape != colour.shape[:2]
            or not np.isfinite(depth).all()):
        return NoDetection(frame.capture_time_s, Sensor.CAMERA, "unusable image")
    return None
