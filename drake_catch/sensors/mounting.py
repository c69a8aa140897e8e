"""Where the sensors sit (true pose) and where perception believes they sit.

Camera frame C (Drake's RgbdSensor): x right, y down, z along the view. Radar frame R
(TI's convention): x right, y along the boresight, z up. Both look along the paper's +Z,
toward the thrower, pitched up by their configured angle.
"""

from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix

from drake_catch.scenario import CalibrationErrorConfig

# Sensor axes looking along paper +Z with no pitch (columns: sensor axes in P).
_R_P_CAMERA = RotationMatrix(np.array([[-1.0, 0, 0], [0, -1.0, 0], [0, 0, 1.0]]))
_R_P_RADAR = RotationMatrix(np.array([[-1.0, 0, 0], [0, 0, 1.0], [0, 1.0, 0]]))


def camera_pose_in_paper(position_m, pitch_deg: float) -> RigidTransform:
    """X_PC of the camera: view axis along +Z, pitched up by pitch_deg."""
    return RigidTransform(_R_P_CAMERA @ RotationMatrix.MakeXRotation(np.radians(pitch_deg)),
                          np.asarray(position_m, dtype=float))


def radar_pose_in_paper(position_m, pitch_deg: float) -> RigidTransform:
    """X_PR of the radar: boresight along +Z, pitched up by pitch_deg."""
    return RigidTransform(_R_P_RADAR @ RotationMatrix.MakeXRotation(np.radians(pitch_deg)),
                          np.asarray(position_m, dtype=float))


def believed_pose(X_PS_true: RigidTransform, error: CalibrationErrorConfig) -> RigidTransform:
    """The pose perception uses: the true one shifted (paper axes) and turned (own axes)."""
    R_error = RollPitchYaw(np.radians(error.rotation_deg)).ToRotationMatrix()
    return RigidTransform(X_PS_true.rotation() @ R_error,
                          X_PS_true.translation() + np.asarray(error.translation_m))
