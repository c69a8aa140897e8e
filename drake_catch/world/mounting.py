"""Where the sensors sit (true pose) and where perception believes they sit.

Camera frame C (Drake's RgbdSensor): x right, y down, z along the view. Radar frame R
(TI's convention): x right, y along the boresight, z up. Both look along the paper's +Z,
toward the thrower, pitched up by their configured angle; a camera may also be turned
about the vertical (the side camera looks across the interception plane).
"""

from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix

from drake_catch.scenario import CalibrationErrorConfig

# Sensor axes looking along paper +Z with no pitch (columns: sensor axes in P).
_R_P_CAMERA = RotationMatrix(np.array([[-1.0, 0, 0], [0, -1.0, 0], [0, 0, 1.0]]))
_R_P_RADAR = RotationMatrix(np.array([[-1.0, 0, 0], [0, 0, 1.0], [0, 1.0, 0]]))


def camera_pose_in_paper(position_m, pitch_deg: float, yaw_deg: float = 0.0) -> RigidTransform:
    """X_PC of a camera: view along +Z, pitched up, then turned about the vertical.

    yaw_deg +90 looks along +X.
    """
    R_yaw = RotationMatrix.MakeYRotation(np.radians(yaw_deg))
    return RigidTransform(
        R_yaw @ _R_P_CAMERA @ RotationMatrix.MakeXRotation(np.radians(pitch_deg)),
        np.asarray(position_m, dtype=float))


def camera_mount(config) -> RigidTransform:
    """X_PC of a configured camera (a DepthCameraConfig: position_m, pitch_deg, yaw_deg)."""
    return camera_pose_in_paper(config.position_m, config.pitch_deg, config.yaw_deg)


def surface_to_centre(point_m, sensor_position_m, offset_m: float) -> np.ndarray:
    """A camera's point moved `offset_m` further along its line of sight.

    A camera's pixels lie on the surface facing it; the toy's centre lies behind them.
    """
    p = np.asarray(point_m, dtype=float)
    line = p - np.asarray(sensor_position_m, dtype=float)
    return p + offset_m * line / max(float(np.linalg.norm(line)), 1e-9)


def radar_pose_in_paper(position_m, pitch_deg: float) -> RigidTransform:
    """X_PR of the radar: boresight along +Z, pitched up by pitch_deg."""
    return RigidTransform(_R_P_RADAR @ RotationMatrix.MakeXRotation(np.radians(pitch_deg)),
                          np.asarray(position_m, dtype=float))


def believed_pose(X_PS_true: RigidTransform, error: CalibrationErrorConfig) -> RigidTransform:
    """The pose perception uses: the true one shifted (paper axes) and turned (own axes)."""
    R_error = RollPitchYaw(np.radians(error.rotation_deg)).ToRotationMatrix()
    return RigidTransform(X_PS_true.rotation() @ R_error,
                          X_PS_true.translation() + np.asarray(error.translation_m))
