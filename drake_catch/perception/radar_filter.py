"""RadarFilter: the paper's baseline selection of Piglet among the radar's points.

Drop static targets (zero radial velocity, within half a velocity bin) and targets
moving away; keep the fastest remaining (most negative radial velocity); convert it to
the paper frame through the *believed* radar pose. The detection carries the point's
Doppler reading too, for predictors that use it. An empty frame, or one with NaNs only,
gives NoDetection.
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from drake_catch.contracts import (
    Detection,
    NoDetection,
    RadarFrame,
    RadarPoint,
    RadialVelocity,
    Sensor,
)
from drake_catch.scenario import RadarConfig


def select_target(frame: RadarFrame, config: RadarConfig) -> RadarPoint | None:
    """The fastest approaching, non-static, finite point; None if there is none."""
    best = None
    for p in frame.points:
        values = (p.x_m, p.y_m, p.z_m, p.radial_velocity_m_s)
        if not all(math.isfinite(v) for v in values):
            continue
        if p.radial_velocity_m_s > -0.5 * config.velocity_resolution_m_s:
            continue  # static, or moving away
        if best is None or p.radial_velocity_m_s < best.radial_velocity_m_s:
            best = p
    return best


class RadarFilter(LeafSystem):
    """Input `radar_frame`; output `detection` (Detection | NoDetection)."""

    def __init__(self, config: RadarConfig, X_PR_believed: RigidTransform):
        super().__init__()
        self._config = config
        self._X_PR = X_PR_believed
        self._frame = self.DeclareAbstractInputPort(
            "radar_frame", AbstractValue.Make(RadarFrame(-1.0, -1)))
        self.DeclareAbstractOutputPort(
            "detection", lambda: AbstractValue.Make(NoDetection(0.0, Sensor.RADAR)),
            lambda context, output: output.set_value(self.locate(self._frame.Eval(context))),
            prerequisites_of_calc={self.input_port_ticket(self._frame.get_index())})

    def locate(self, frame: RadarFrame) -> Detection | NoDetection:
        target = select_target(frame, self._config)
        if target is None:
            return NoDetection(frame.capture_time_s, Sensor.RADAR, "no moving target")
        p_R = np.array([target.x_m, target.y_m, target.z_m])
        c = self._config
        # Noise plus the uniform error of the velocity bins.
        std = math.hypot(c.velocity_noise_m_s, c.velocity_resolution_m_s / math.sqrt(12.0))
        doppler = RadialVelocity(
            value_m_s=float(target.radial_velocity_m_s), std_m_s=std,
            period_m_s=2.0 * c.max_velocity_m_s)
        return Detection(capture_time_s=frame.capture_time_s,
                         position_m=tuple(float(v) for v in self._X_PR @ p_R),
                         sensor=Sensor.RADAR, covariance_m2=self._covariance(p_R),
                         sensor_position_m=tuple(float(v) for v in self._X_PR.translation()),
                         radial_velocity=doppler)

    def _covariance(self, p_R: np.ndarray) -> tuple[float, ...]:
        """Range, azimuth and elevation noise mapped to Cartesian, in the paper frame."""
        c = self._config
        r = float(np.linalg.norm(p_R))
        u = p_R / r  # along the line of sight
        east = np.array([u[1], -u[0], 0.0])
        east = east / (np.linalg.norm(east) or 1.0)
        up = np.cross(east, u)
        sigmas = (c.range_noise_m, r * math.radians(c.azimuth_noise_deg),
                  r * math.radians(c.elevation_noise_deg))
        axes = np.column_stack([u, east, up])
        covariance_R = axes @ np.diag(np.square(sigmas)) @ axes.T
        R = self._X_PR.rotation().matrix()
        return tuple(float(v) for v in (R @ covariance_R @ R.T).ravel())
