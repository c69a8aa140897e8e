"""Camera calibration against surveyed target positions (extrinsics only; ours).

The real procedure: Piglet on a stand is placed at surveyed points across the throwing
volume; the camera pipeline locates it through the pose it currently believes; the
pose that best maps what the camera measured onto the surveyed points is the new
belief. Here each station is a rendering (Piglet's pose is set, nothing is simulated)
through the same RgbdSensor, CameraModel (noise, invalid depth) and colour filter as the
closed loop. The camera's pixels lie on the surface facing it, so each measured point
is moved back along its line of sight by the EKF's surface offset before the fit. The
fit is Kabsch's least-squares rigid transform. In the simulator the result is written
as the residual calibration error (new belief minus truth), which the scenario keeps.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.multibody.math import SpatialVelocity

from drake_catch.contracts import Detection
from drake_catch.frames import X_WP
from drake_catch.scenario import CalibrationErrorConfig, Scenario
from drake_catch.seeding import seed_all
from drake_catch.sensors.mounting import believed_pose, camera_pose_in_paper


@dataclass(frozen=True)
class CameraCalibration:
    """The fitted pose, the residual error it leaves, and how well the points fit."""

    X_PC_fitted: RigidTransform
    residual_error: CalibrationErrorConfig
    stations_used: int
    rms_residual_m: float


def kabsch(source: np.ndarray, target: np.ndarray) -> RigidTransform:
    """The rigid transform X minimising sum |X source_i - target_i|^2 (N x 3 each)."""
    source_mean, target_mean = source.mean(axis=0), target.mean(axis=0)
    H = (source - source_mean).T @ (target - target_mean)
    U, _, Vt = np.linalg.svd(H)
    sign = np.sign(np.linalg.det(Vt.T @ U.T))
    R = Vt.T @ np.diag([1.0, 1.0, sign]) @ U.T
    return RigidTransform(RotationMatrix(R), target_mean - R @ source_mean)


def calibration_error_between(X_true: RigidTransform,
                              X_believed: RigidTransform) -> CalibrationErrorConfig:
    """The error config that `believed_pose` turns X_true into X_believed."""
    R_error = X_true.rotation().inverse() @ X_believed.rotation()
    return CalibrationErrorConfig(
        translation_m=[float(v) for v in X_believed.translation() - X_true.translation()],
        rotation_deg=[float(math.degrees(v)) for v in RollPitchYaw(R_error).vector()])


def survey_stations(X_PC: RigidTransform, count: int, rng: np.random.Generator,
                    range_m: tuple[float, float] = (1.5, 6.0),
                    half_angles_deg: tuple[float, float] = (25.0, 18.0)) -> np.ndarray:
    """Target positions spread over the camera's view (paper frame), N x 3."""
    points = []
    for _ in range(count):
        distance = rng.uniform(*range_m)
        x = math.tan(math.radians(rng.uniform(-half_angles_deg[0], half_angles_deg[0])))
        y = math.tan(math.radians(rng.uniform(-half_angles_deg[1], half_angles_deg[1])))
        ray = np.array([x, y, 1.0]) / math.sqrt(1 + x * x + y * y)
        points.append(X_PC @ (distance * ray))
    return np.array(points)


def calibrate_camera(scenario: Scenario, stations: int = 40, frames_per_station: int = 5,
                     survey_noise_m: float = 0.002, seed: int = 0) -> CameraCalibration:
    """Locates a surveyed Piglet at `stations` points and fits the camera's pose."""
    from drake_catch.cell import build_cell

    cell_scenario = copy.deepcopy(scenario)  # the caller's scenario keeps its pipeline
    cell_scenario.perception.localizer = "colour"
    cell_scenario.predictor.name = "ekf"
    cell = build_cell(cell_scenario)
    rng = np.random.default_rng(seed)
    X_PC_true = camera_pose_in_paper(scenario.camera.position_m, scenario.camera.pitch_deg)
    X_PC_believed = believed_pose(X_PC_true, scenario.camera.calibration_error)
    localizer = cell.diagram.GetSubsystemByName("colour_filter")
    context = cell.diagram.CreateDefaultContext()
    seed_all(cell.diagram, context, seed)
    plant_context = cell.plant.GetMyMutableContextFromRoot(context)
    camera_context = cell.camera_model.GetMyContextFromRoot(context)
    offset = scenario.predictor.ekf.camera_surface_offset_m
    measured, surveyed = [], []
    for station, p_P in enumerate(survey_stations(X_PC_true, stations, rng)):
        orientation = RotationMatrix(RollPitchYaw(rng.uniform(-math.pi, math.pi, 3)))
        cell.plant.SetFreeBodyPose(plant_context, cell.piglet,
                                   X_WP @ RigidTransform(orientation, p_P))
        cell.plant.SetFreeBodySpatialVelocity(plant_context, cell.piglet,
                                            SpatialVelocity.Zero())
        points_C = []
        for frame in range(frames_per_station):
            index = station * frames_per_station + frame
            detection = localizer.locate(cell.camera_model.render_frame(camera_context, index))
            if isinstance(detection, Detection):
                p_C = X_PC_believed.inverse() @ np.asarray(detection.position_m)
                points_C.append(p_C + offset * p_C / np.linalg.norm(p_C))
        if points_C:
            measured.append(np.mean(points_C, axis=0))
            surveyed.append(p_P + rng.normal(0.0, survey_noise_m, 3))
    if len(measured) < 4:
        raise ValueError(f"only {len(measured)} of {stations} stations were seen by the "
                         "camera; at least 4 are needed")
    measured, surveyed = np.array(measured), np.array(surveyed)
    X_PC_fitted = kabsch(measured, surveyed)
    residuals = np.linalg.norm((X_PC_fitted.rotation().matrix() @ measured.T).T
                               + X_PC_fitted.translation() - surveyed, axis=1)
    return CameraCalibration(X_PC_fitted, calibration_error_between(X_PC_true, X_PC_fitted),
                             len(measured), float(np.sqrt(np.mean(residuals**2))))
