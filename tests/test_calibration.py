"""Calibration: the camera against a surveyed target, the radar against the camera in
flight; the fits, their inverse, the command."""

import math

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw

from drake_catch.contracts import Detection, Sensor, Track
from drake_catch.lab.calibration import (
    calibrate_camera,
    calibration_error_between,
    fit_radar_pose,
    kabsch,
    radar_to_camera_pairs,
)
from drake_catch.scenario import CalibrationErrorConfig, Scenario, load_scenario
from drake_catch.world.aerodynamics import drag_constant_per_m, propagate
from drake_catch.world.mounting import believed_pose, camera_pose_in_paper, radar_pose_in_paper
from tests.cli_runner import assert_one_line_error, run_cli, run_main


def test_kabsch_recovers_a_known_rigid_transform():
    rng = np.random.default_rng(0)
    X = RigidTransform(RollPitchYaw(0.3, -0.2, 1.1), [0.5, -1.0, 2.0])
    source = rng.uniform(-2, 2, (30, 3))
    target = (X.rotation().matrix() @ source.T).T + X.translation()
    fitted = kabsch(source, target + rng.normal(0, 1e-4, target.shape))
    assert np.allclose(fitted.GetAsMatrix4(), X.GetAsMatrix4(), atol=1e-4)


def test_the_error_between_two_poses_inverts_believed_pose():
    rng = np.random.default_rng(1)
    X_true = camera_pose_in_paper([0.1, 0.0, -0.05], 30.0)
    for _ in range(5):
        error = CalibrationErrorConfig(list(rng.uniform(-0.05, 0.05, 3)),
                                       list(rng.uniform(-3, 3, 3)))
        again = calibration_error_between(X_true, believed_pose(X_true, error))
        assert np.allclose(again.translation_m, error.translation_m, atol=1e-12)
        assert np.allclose(again.rotation_deg, error.rotation_deg, atol=1e-9)


def test_radar_fit_recovers_its_pose_through_coarse_elevation_and_outliers():
    """Radar-frame points with the IWR1443's anisotropic noise (3 cm range, 25 cm
    elevation) and 10 % gross outliers, against exact camera points."""
    rng = np.random.default_rng(2)
    X_PR = RigidTransform(RollPitchYaw(0.4, -0.2, 0.3), [0.08, -0.05, 0.02])
    camera_P = np.column_stack([rng.uniform(-0.4, 0.4, 600), rng.uniform(0.0, 2.0, 600),
                                rng.uniform(0.5, 5.0, 600)])
    radar_R = (X_PR.inverse().rotation().matrix() @ camera_P.T).T + X_PR.inverse().translation()
    # Radar frame: x right, y along the boresight (range), z up (elevation).
    radar_R += rng.normal(0.0, 1.0, radar_R.shape) * np.array([0.08, 0.03, 0.25])
    outliers = rng.random(600) < 0.1
    radar_R[outliers] += rng.normal(0.0, 1.5, (outliers.sum(), 3))
    fitted, keep = fit_radar_pose(radar_R, camera_P)
    error = calibration_error_between(X_PR, fitted)
    assert keep[outliers].mean() < 0.2 and keep[~outliers].mean() > 0.9
    assert math.hypot(*error.translation_m) < 0.02
    assert max(map(abs, error.rotation_deg)) < 0.5


def test_radar_camera_pairs_map_the_radar_onto_the_camera_flight():
    """A drag flight seen exactly by both sensors (the camera on the surface facing it,
    the radar through a believed pose): pairs lie inside the camera's span, and the fit
    gives back the pose the radar's points came through."""
    k = drag_constant_per_m(Scenario().aerodynamics, 0.15)
    p0, v0 = np.array([0.05, 1.1, 5.5]), np.array([-0.1, 3.0, -7.0])
    camera_at, offset = np.zeros(3), 0.04
    X_PR_believed = radar_pose_in_paper([0.08, -0.05, 0.0], 25.0)
    detections = []
    for t in np.arange(0.1, 0.6, 1 / 30):
        p, _ = propagate(p0, v0, k, float(t))
        line = (p - camera_at) / np.linalg.norm(p - camera_at)
        detections.append(Detection(float(t), tuple(p - offset * line), Sensor.CAMERA,
                                    sensor_position_m=tuple(camera_at)))
    for t in np.arange(0.0, 0.8, 1 / 30) + 0.01:
        p, _ = propagate(p0, v0, k, float(t))
        detections.append(Detection(float(t), tuple(p), Sensor.RADAR))
    radar_R, camera_P = radar_to_camera_pairs(Track(tuple(detections)), X_PR_believed, offset)
    # Radar captures between the first and the last camera capture only (0.11 .. 0.57 s).
    assert len(radar_R) == 14
    assert np.abs(X_PR_believed @ radar_R.T - camera_P.T).max() < 0.002
    fitted, keep = fit_radar_pose(radar_R, camera_P)
    assert keep.all()
    error = calibration_error_between(X_PR_believed, fitted)
    assert math.hypot(*error.translation_m) < 0.01 and max(map(abs, error.rotation_deg)) < 0.2


@pytest.mark.slow
def test_calibration_shrinks_the_default_cameras_error():
    scenario = Scenario()
    before = scenario.camera.calibration_error
    result = calibrate_camera(scenario, stations=80, seed=1)
    after = result.residual_error
    # Measured: 71 of 80 stations seen, 0.4 cm and 0.11 deg left of 2.1 cm and 0.8 deg.
    assert result.stations_used >= 60
    assert math.hypot(*after.translation_m) < 0.01 < math.hypot(*before.translation_m)
    assert max(map(abs, after.rotation_deg)) < 0.25 < max(map(abs, before.rotation_deg))


def test_calibrate_command_writes_a_calibrated_scenario(tmp_path):
    out = tmp_path / "calibrated.yaml"
    result = run_cli("calibrate", "--out", str(out), "--stations", "12")
    assert result.returncode == 0, result.stderr
    assert "after calibration" in result.stdout and "radar:" not in result.stdout
    calibrated = load_scenario(out).camera.calibration_error
    default = Scenario().camera.calibration_error
    assert max(map(abs, calibrated.rotation_deg)) < max(map(abs, default.rotation_deg))


@pytest.mark.slow
def test_calibrate_command_corrects_a_grossly_mis_mounted_radar(tmp_path):
    """A radar 7.1 cm and 4 deg off (a perfectly calibrated camera): 8 throws bring it
    within about 1 deg (measured: 2.1 cm, 0.92 deg; the radar's 25-30 cm elevation
    noise limits it, so the default's 0.9 deg is not improved on)."""
    scenario = tmp_path / "mis_mounted.yaml"
    scenario.write_text(
        "camera:\n  calibration_error:\n    translation_m: [0, 0, 0]\n"
        "    rotation_deg: [0, 0, 0]\n"
        "radar:\n  calibration_error:\n    translation_m: [0.05, -0.04, 0.03]\n"
        "    rotation_deg: [3.0, -4.0, 2.5]\n")
    out = tmp_path / "calibrated.yaml"
    result = run_cli("calibrate", "--scenario", str(scenario), "--out", str(out),
                     "--stations", "12", "--radar-throws", "8", "--seed", "3")
    assert result.returncode == 0, result.stderr
    assert "radar: believed pose off by 7.1 cm, 4.00 deg" in result.stdout
    calibrated = load_scenario(out).radar.calibration_error
    assert max(map(abs, calibrated.rotation_deg)) < 1.5
    assert math.hypot(*calibrated.translation_m) < 0.04


@pytest.mark.parametrize("args, expected", [
    (["--stations", "2"], "--stations"),
    (["--radar-throws", "-1"], "--radar-throws"),
    (["--out", "."], "is a folder"),
])
def test_calibrate_bad_arguments(tmp_path, args, expected):
    argv = ["calibrate", "--out", str(tmp_path / "x.yaml"), *args]
    assert_one_line_error(run_main(*argv), expected)


def test_a_calibration_error_beyond_the_mounting_is_refused(tmp_path):
    scenario = tmp_path / "bad.yaml"
    scenario.write_text("camera:\n  calibration_error:\n    translation_m: [0.5, 0, 0]\n")
    result = run_cli("calibrate", "--scenario", str(scenario), "--out",
                     str(tmp_path / "x.yaml"))
    assert_one_line_error(result, "calibration_error.translation_m")
