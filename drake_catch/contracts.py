"""The values that cross between systems, each defined once.

A camera model outputs `CameraFrame | OutOfViewFrame | NoFrame`, the radar model a
`RadarFrame` of `RadarPoint`s; a localiser outputs `Detection | NoDetection`; the track
collects detections into a `Track`; a predictor outputs `InterceptEstimate |
NoEstimate`. "Nothing yet" is an explicit value, never a NaN or a zero position. All
positions are in the paper frame (drake_catch.frames), all times are simulation times
in seconds.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Any

import numpy as np
from pydrake.common.value import AbstractValue


class Sensor(enum.Enum):
    """Which sensor a detection came from (the paper's sensor flag: camera 1, radar 0)."""

    CAMERA = "camera"
    RADAR = "radar"
    # The optional second D435 beside the interception plane (scenario.side_camera).
    SIDE_CAMERA = "side_camera"


# The sensors that see Piglet's surface in an image (their localisers are camera ones).
CAMERA_SENSORS = (Sensor.CAMERA, Sensor.SIDE_CAMERA)


@dataclass(frozen=True)
class RadialVelocity:
    """A Doppler measurement: speed along the line of sight from the sensor's origin.

    Negative when approaching. A pulsed radar knows it only modulo `period_m_s`
    (2 v_max: faster targets alias); 0 means unambiguous.
    """

    value_m_s: float
    std_m_s: float
    period_m_s: float = 0.0


@dataclass(frozen=True)
class Detection:
    """One located Piglet: when the sensor captured it, where, and by which sensor."""

    capture_time_s: float
    position_m: tuple[float, float, float]
    sensor: Sensor
    # Optional 3x3 position covariance [m^2], row-major, when the localiser knows it.
    covariance_m2: tuple[float, ...] | None = None
    # Where the sensor was believed to be (paper frame) [m], when the localiser says.
    sensor_position_m: tuple[float, float, float] | None = None
    # The radar's Doppler reading of the same target, when the sensor measures one.
    radial_velocity: RadialVelocity | None = None


@dataclass(frozen=True)
class NoDetection:
    """A sensor frame in which the localiser found no Piglet."""

    capture_time_s: float
    sensor: Sensor
    reason: str = ""


@dataclass(frozen=True)
class Track:
    """The detections of the current throw, oldest first."""

    detections: tuple[Detection, ...] = ()


@dataclass(frozen=True)
class InterceptEstimate:
    """Where and when the Piglet will cross the interception plane, as one predictor saw it.

    computed_time_s is when the predictor read its inputs; available_time_s is when the
    estimate reaches the controller, after the modelled latency.
    """

    predictor: str
    computed_time_s: float
    available_time_s: float
    point_m: tuple[float, float]  # (X, Y) on the plane Z = -0.4 m
    arrival_time_s: float
    # Piglet's velocity as it crosses the plane [m/s], when the predictor knows it (the
    # cushioning catch moves the basket along it).
    velocity_m_s: tuple[float, float, float] | None = None


@dataclass(frozen=True)
class NoEstimate:
    """No prediction yet: the arm stays at home."""

    reason: str = "no estimate yet"


InterceptPortValue = InterceptEstimate | NoEstimate


# Sensor outputs: what a camera or the radar delivers to the localisers.
@dataclass(frozen=True)
class CameraFrame:
    """One processed frame: RGB uint8 (H, W, 3), depth float32 metres (0 = invalid)."""

    capture_time_s: float
    index: int
    colour: np.ndarray
    depth_m: np.ndarray

    def __deepcopy__(self, memo) -> CameraFrame:
        # Read-only arrays in a frozen record: Drake's state copies can share it.
        return self


@dataclass(frozen=True)
class OutOfViewFrame:
    """A frame captured while Piglet could not be in view; not rendered."""

    capture_time_s: float
    index: int


@dataclass(frozen=True)
class NoFrame:
    """Nothing captured yet (or still in transit)."""

    reason: str = "no frame yet"


@dataclass(frozen=True)
class RadarPoint:
    x_m: float
    y_m: float
    z_m: float
    radial_velocity_m_s: float
    snr_db: float
    # Ground truth of what made the point (piglet, thrower, clutter, ghost), for tests
    # and analysis only; the radar itself does not report it.
    source: str = ""


@dataclass(frozen=True)
class RadarFrame:
    """One frame of detected points, in the radar frame."""

    capture_time_s: float
    index: int
    points: tuple[RadarPoint, ...] = ()

    def __deepcopy__(self, memo) -> RadarFrame:
        return self


@dataclass(frozen=True)
class SensorOutputs:
    """The sensors' output ports in one cell (None: not in it), as perception reads them.

    `frame` of `CameraFrame | OutOfViewFrame | NoFrame` per camera, `radar_frame` of a
    `RadarFrame`. The cell's sensors step makes it; its perception step takes it.
    """

    camera_frame: Any = None
    side_camera_frame: Any = None
    radar_frame: Any = None


def intercept_model_value() -> AbstractValue:
    """Model value for every port that carries an interception estimate."""
    return AbstractValue.Make(NoEstimate())
