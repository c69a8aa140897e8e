"""Sensor extrinsics: the camera against surveyed targets, the radar against the camera.

The real procedure: Piglet on a stand is placed at surveyed points across the throwing
volume; the camera pipeline locates it through the pose it currently believes; the
pose that best maps what the camera measured onto the surveyed points is the new
belief. Here each station is a rendering (Piglet's pose is set, nothing is simulated)
through the same RgbdSensor, CameraModel (noise, invalid depth) and colour filter as the
closed loop. The camera's pixels lie on the surface facing it, so each measured point
is moved back along its line of sight by the EKF's surface offset before the fit. The
fit is Kabsch's least-squares rigid transform. In the simulator the result is written
as the residual calibration error (new belief minus truth), which the scenario keeps.

A radar does not see a still target (it finds Piglet by its Doppler), so the radar is
calibrated from throws: each throw's camera detections, moved to the toy's centre and
smoothed by a cubic per axis over the camera's span, give where Piglet was at each radar
capture; the radar's own measurements (in its believed frame) are fitted onto those
points by Kabsch, trimming outliers (the radar's elevation is coarse, and it sometimes
picks the thrower's hand). Only the radar and camera detections are used, as in a lab.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.multibody.math import SpatialVelocity

from drake_catch.cell import build_cell
from drake_catch.contracts import Detection, Sensor, Track
from drake_catch.frames import X_WP
from drake_catch.scenario import CalibrationErrorConfig, Scenario
from drake_catch.seeding import seed_all
from drake_catch.world.mounting import (
    believed_pose,
    camera_mount,
    radar_pose_in_paper,
    surface_to_centre,
)


@dataclass(frozen=True)
class CameraCalibration:
    """The fitted pose, the residual error it leaves, and how well the points fit."""

    X_PC_fitted: RigidTransform
    residual_error: CalibrationErrorConfig
    stations_used: int
    rms_residual_m: float


@dataclass(frozen=True)
class RadarCalibration:
    """The fitted radar pose, the residual error it leaves, and the points it used."""

    X_PR_fitted: RigidTransform
    residual_error: CalibrationErrorConfig
    throws_used: int
    points_used: int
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
    cell_scenario = copy.deepcopy(scenario)  # the caller's scenario keeps its pipeline
    cell_scenario.perception.localizer = "colour"
    cell_scenario.predictor.name = "ekf"
    cell = build_cell(cell_scenario)
    rng = np.random.default_rng(seed)
    X_PC_true = camera_mount(scenario.camera)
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
                points_C.append(camera_point(detection, X_PC_believed, offset))
        if points_C:
            measured.append(np.mean(points_C, axis=0))
            surveyed.append(p_P + rng.normal(0.0, survey_noise_m, 3))
    return fit_camera_pose(measured, surveyed, X_PC_true, stations)


def camera_point(detection: Detection, X_PC_believed: RigidTransform,
                 surface_offset_m: float) -> np.ndarray:
    """A detection's toy centre in the camera frame (back through the believed pose)."""
    p_C = X_PC_believed.inverse() @ np.asarray(detection.position_m)
    return surface_to_centre(p_C, np.zeros(3), surface_offset_m)


def fit_camera_pose(measured_C, surveyed_P, X_PC_reference: RigidTransform,
                    stations: int) -> CameraCalibration:
    """Kabsch's pose from the stations' camera-frame points onto their surveyed points.

    The error is the fitted pose against `X_PC_reference` (the true mount in the
    simulator; the scenario's nominal mount for a lab, where it is the new belief).
    """
    if len(measured_C) < 4:
        raise ValueError(f"only {len(measured_C)} of {stations} stations were seen by the "
                         "camera; at least 4 are needed")
    measured, surveyed = np.array(measured_C), np.array(surveyed_P)
    X_PC_fitted = kabsch(measured, surveyed)
    residuals = np.linalg.norm((X_PC_fitted.rotation().matrix() @ measured.T).T
                               + X_PC_fitted.translation() - surveyed, axis=1)
    return CameraCalibration(X_PC_fitted,
                             calibration_error_between(X_PC_reference, X_PC_fitted),
                             len(measured), float(np.sqrt(np.mean(residuals**2))))


def _camera_reference(track: Track, surface_offset_m: float, degree: int = 3):
    """A smooth flight through a track's camera detections (surface moved to the centre).

    Returns (t_min, t_max, coefficients per axis), or None with too few detections.
    """
    camera = [d for d in track.detections if d.sensor == Sensor.CAMERA
              and d.sensor_position_m is not None]
    if len(camera) < degree + 4:
        return None
    t = np.array([d.capture_time_s for d in camera])
    points = np.array([surface_to_centre(d.position_m, d.sensor_position_m, surface_offset_m)
                       for d in camera])
    keep = np.ones(len(t), dtype=bool)
    for _ in range(3):  # drop the few blurred or border-cut frames
        coefficients = [np.polyfit(t[keep], points[keep, axis], degree) for axis in range(3)]
        fitted = np.column_stack([np.polyval(c, t) for c in coefficients])
        residual = np.linalg.norm(points - fitted, axis=1)
        keep = residual <= max(3.0 * float(np.median(residual[keep])), 0.01)
        if keep.sum() < degree + 4:
            return None
    return float(t[keep].min()), float(t[keep].max()), coefficients


def radar_to_camera_pairs(track: Track, X_PR_believed: RigidTransform,
                          surface_offset_m: float) -> tuple[np.ndarray, np.ndarray]:
    """(radar points in its believed frame, camera reference points in P), N x 3 each.

    Only radar captures inside the camera's span are paired: no extrapolation.
    """
    reference = _camera_reference(track, surface_offset_m)
    if reference is None:
        return np.zeros((0, 3)), np.zeros((0, 3))
    t_min, t_max, coefficients = reference
    X_RP = X_PR_believed.inverse()
    radar, camera = [], []
    for d in track.detections:
        if d.sensor != Sensor.RADAR or not t_min <= d.capture_time_s <= t_max:
            continue
        radar.append(X_RP @ np.asarray(d.position_m))
        camera.append([np.polyval(c, d.capture_time_s) for c in coefficients])
    return np.array(radar).reshape(-1, 3), np.array(camera).reshape(-1, 3)


def fit_radar_pose(radar_R: np.ndarray, camera_P: np.ndarray,
                   trim_iterations: int = 4) -> tuple[RigidTransform, np.ndarray]:
    """Kabsch of radar-frame points onto camera points, trimming at 3 robust sigmas.

    Returns the pose and the mask of the pairs it kept.
    """
    keep = np.ones(len(radar_R), dtype=bool)
    for _ in range(trim_iterations):
        if keep.sum() < 4:
            raise ValueError(f"only {int(keep.sum())} radar-camera pairs left; at least "
                             "4 are needed")
        X = kabsch(radar_R[keep], camera_P[keep])
        residual = np.linalg.norm((X.rotation().matrix() @ radar_R.T).T + X.translation()
                                  - camera_P, axis=1)
        keep = residual <= 3.0 * 1.4826 * float(np.median(residual[keep]))
    return X, keep


class CalibrationThrows(NamedTuple):
    """Recorded throws' tracks, and the thrown object's nominal drag k [1/m]."""

    tracks: list[Track]
    nominal_drag_per_m: float


def calibration_tracks(scenario: Scenario, throws: int, seed: int = 0) -> CalibrationThrows:
    """The tracks of `throws` simulated throws, and the object's nominal drag k [1/m].

    Seeds SEED, SEED+1, ..., the distances in turn, through the colour filter and the
    radar, as a lab records its throws.
    """
    cell_scenario = copy.deepcopy(scenario)
    cell_scenario.perception.localizer = "colour"
    cell_scenario.perception.radar = True
    cell_scenario.predictor.name = "ekf"
    cell = build_cell(cell_scenario)
    distances = scenario.throw.distances_m
    tracks = []
    for i in range(throws):
        cell.simulate(cell.sample_throw(distances[(seed + i) % len(distances)], seed + i))
        tracks.append(cell.final_track(cell.simulator().get_context()))
    return CalibrationThrows(tracks, cell.drag_constant_per_m)


def calibrate_radar(scenario: Scenario, throws: int = 20, seed: int = 0) -> RadarCalibration:
    """Fits the radar's pose to the camera's view of `throws` simulated throws.

    The scenario's camera calibration is the one the reference comes through, so
    calibrate the camera first.
    """
    return fit_radar_from_tracks(scenario, calibration_tracks(scenario, throws, seed).tracks)


def fit_radar_from_tracks(scenario: Scenario, tracks: list[Track]) -> RadarCalibration:
    """The radar's pose from throws' tracks (each with camera and radar detections).

    The error is the fitted pose against the scenario's radar mount (the truth in the
    simulator; for a lab, the nominal mount, where it is the new belief).
    """
    throws = len(tracks)
    X_PR_true = radar_pose_in_paper(scenario.radar.position_m, scenario.radar.pitch_deg)
    X_PR_believed = believed_pose(X_PR_true, scenario.radar.calibration_error)
    offset = scenario.predictor.ekf.camera_surface_offset_m
    radar_points, camera_points, used = [], [], 0
    for track in tracks:
        radar_R, camera_P = radar_to_camera_pairs(track, X_PR_believed, offset)
        if len(radar_R):
            radar_points.append(radar_R)
            camera_points.append(camera_P)
            used += 1
    if not radar_points:
        raise ValueError(f"none of the {throws} calibration throws was seen by both the "
                         "camera and the radar")
    radar_R, camera_P = np.concatenate(radar_points), np.concatenate(camera_points)
    X_PR_fitted, keep = fit_radar_pose(radar_R, camera_P)
    residual = np.linalg.norm((X_PR_fitted.rotation().matrix() @ radar_R[keep].T).T
                              + X_PR_fitted.translation() - camera_P[keep], axis=1)
    return RadarCalibration(X_PR_fitted, calibration_error_between(X_PR_true, X_PR_fitted),
                            used, int(keep.sum()), float(np.sqrt(np.mean(residual**2))))
