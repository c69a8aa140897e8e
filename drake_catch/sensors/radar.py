"""RadarModel: the TI IWR1443's detected-object output, frame by frame.

Its parameters (RadarConfig) come from the datasheet and TI's demo documentation
(docs/sources.md, "TI IWR1443").

Each frame (default 30 fps) lists points (x, y, z, radial velocity, SNR) in the radar's
own frame (x right, y boresight, z up), as the TI demo's detected-object output does:
- Piglet, a weak plush reflector: SNR falls as R^-4 from `piglet_snr_at_1m_db`, with
  2 dB fading; it is detected above the CFAR threshold, at most with
  `max_detection_probability`. Range, azimuth and (much worse) elevation get Gaussian
  noise as the datasheet implies;
- the thrower's arm and hand, strong reflectors that move then recede, and the torso;
- static clutter (zero radial velocity) at fixed points of the cell; ghost points near
  the sensor, multipath of static objects, so with zero Doppler too; and ghosts 1-2 m
  beyond a detected part of the thrower (multipath of a mover, with its Doppler);
- radial velocity (d range / dt, negative when approaching) with noise, quantised to the
  chirp's velocity resolution and wrapped into [-v_max, v_max): beyond v_max it aliases.
Every draw comes from the throw's seed and the frame number.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity

from drake_catch.contracts import RadarFrame, RadarPoint
from drake_catch.scenario import RadarConfig
from drake_catch.seeding import SeededSystem

# Extra SNR of a human arm or hand over the plush toy [dB] (skin and bone reflect well).
_HUMAN_SNR_GAIN_DB = 12.0
_FADING_STD_DB = 2.0
# Chance that a detected part of the thrower also shows a multipath ghost.
_PERSON_GHOST_PROBABILITY = 0.3


def wrap_velocity(v: float, v_max: float) -> float:
    """Doppler aliasing: velocities wrap into [-v_max, v_max)."""
    return (v + v_max) % (2 * v_max) - v_max


def quantise(v: float, resolution: float) -> float:
    return resolution * round(v / resolution)


class RadarModel(SeededSystem):
    """Plant poses and velocities, and the thrower's reflectors in; `radar_frame` out."""

    def __init__(self, config: RadarConfig, X_WR: RigidTransform, piglet_body_index,
                 target_snr_offset_db: float = 0.0):
        super().__init__(salt="radar")
        self._config = config
        # The thrown object's echo against Piglet's (scenario/objects.py) [dB].
        self._target_snr_offset_db = float(target_snr_offset_db)
        self._X_RW = X_WR.inverse()
        self._body = int(piglet_body_index)
        self._poses = self.DeclareAbstractInputPort(
            "body_poses", AbstractValue.Make([RigidTransform()]))
        self._velocities = self.DeclareAbstractInputPort(
            "body_spatial_velocities", AbstractValue.Make([SpatialVelocity()]))
        self._reflectors = self.DeclareAbstractInputPort("reflectors", AbstractValue.Make([]))
        # Fixed clutter of the cell (walls, robot, pedestal), the same for every throw.
        rng = np.random.default_rng(1443)
        self._clutter = [self._spherical_to_point(rng.uniform(1.0, 8.0),
                                                  rng.uniform(-0.8, 0.8),
                                                  rng.uniform(-0.4, 0.3))
                         for _ in range(config.static_clutter_points)]
        self._frame = self.DeclareAbstractState(AbstractValue.Make(RadarFrame(-1.0, -1)))
        self.DeclarePeriodicUnrestrictedUpdateEvent(1.0 / config.fps, 0.0, self._capture)
        self.DeclareAbstractOutputPort(
            "radar_frame", lambda: AbstractValue.Make(RadarFrame(-1.0, -1)),
            lambda context, output: output.set_value(
                context.get_abstract_state(self._frame).get_value()))

    @staticmethod
    def _spherical_to_point(r: float, azimuth: float, elevation: float) -> np.ndarray:
        return r * np.array([math.cos(elevation) * math.sin(azimuth),
                             math.cos(elevation) * math.cos(azimuth), math.sin(elevation)])

    def _measure(self, rng, p_R: np.ndarray, v_R: np.ndarray, snr_1m_db: float,
                 static: bool = False):
        """A noisy detection of a reflector, or None if not detected / out of view.

        A static reflector falls in the zero-Doppler bin exactly.
        """
        c = self._config
        r = float(np.linalg.norm(p_R))
        if r < 0.1 or r > c.max_range_m:
            return None
        azimuth = math.atan2(p_R[0], p_R[1])
        elevation = math.asin(p_R[2] / r)
        if (abs(math.degrees(azimuth)) > c.azimuth_half_fov_deg
                or abs(math.degrees(elevation)) > c.elevation_half_fov_deg):
            return None
        snr = snr_1m_db - 40.0 * math.log10(r) + rng.normal(0.0, _FADING_STD_DB)
        if snr < c.detection_threshold_db or rng.uniform() > c.max_detection_probability:
            return None
        radial = float(p_R @ v_R) / r + rng.normal(0.0, c.velocity_noise_m_s)
        radial = 0.0 if static else wrap_velocity(quantise(radial, c.velocity_resolution_m_s),
                                                   c.max_velocity_m_s)
        point = self._spherical_to_point(
            r + rng.normal(0.0, c.range_noise_m),
            azimuth + math.radians(rng.normal(0.0, c.azimuth_noise_deg)),
            elevation + math.radians(rng.normal(0.0, c.elevation_noise_deg)))
        return RadarPoint(*map(float, point), radial_velocity_m_s=radial, snr_db=float(snr))

    def _ghost(self, rng, p_R: np.ndarray, radial: float, source: str) -> RadarPoint:
        point = self._spherical_to_point(*p_R)
        c = self._config
        return RadarPoint(*map(float, point), radial_velocity_m_s=float(radial),
                          snr_db=float(rng.uniform(c.detection_threshold_db,
                                                   c.detection_threshold_db + 6)),
                          source=source)

    def _capture(self, context, state) -> None:
        c = self._config
        t = context.get_time()
        index = int(round(t * c.fps))
        rng = self.generator(context, index)
        R_RW = self._X_RW.rotation()
        points = []
        piglet = self._measure(
            rng, self._X_RW @ self._poses.Eval(context)[self._body].translation(),
            R_RW @ self._velocities.Eval(context)[self._body].translational(),
            c.piglet_snr_at_1m_db + self._target_snr_offset_db)
        if piglet is not None:
            points.append(replace(piglet, source="piglet"))
        for reflector in self._reflectors.Eval(context):
            point = self._measure(rng, self._X_RW @ reflector.position_W,
                                  R_RW @ reflector.velocity_W,
                                  c.piglet_snr_at_1m_db + _HUMAN_SNR_GAIN_DB + reflector.rcs_db)
            if point is None:
                continue
            points.append(replace(point, source="thrower"))
            if rng.uniform() < _PERSON_GHOST_PROBABILITY:
                r = math.dist((0, 0, 0), (point.x_m, point.y_m, point.z_m))
                azimuth = math.atan2(point.x_m, point.y_m)
                elevation = math.asin(point.z_m / r)
                points.append(self._ghost(rng, (r + rng.uniform(1.0, 2.0), azimuth, elevation),
                                          point.radial_velocity_m_s, "ghost"))
        for p_R in self._clutter:
            point = self._measure(rng, p_R, np.zeros(3), c.piglet_snr_at_1m_db + 15.0,
                                  static=True)
            if point is not None:
                points.append(replace(point, source="clutter"))
        for _ in range(rng.poisson(c.ghost_points_mean)):
            points.append(self._ghost(rng, (rng.uniform(0.2, 1.2), rng.uniform(-1.0, 1.0),
                                            rng.uniform(-0.6, 0.6)), 0.0, "ghost"))
        state.get_mutable_abstract_state(self._frame).set_value(
            RadarFrame(capture_time_s=t, index=index, points=tuple(points)))
