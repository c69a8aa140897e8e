"""Camera calibration against a surveyed target: the fit, its inverse, the command."""

import math

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw

from drake_catch.scenario import CalibrationErrorConfig, Scenario, load_scenario
from drake_catch.sensors.calibration import (
    calibrate_camera,
    calibration_error_between,
    kabsch,
)
from drake_catch.sensors.mounting import believed_pose, camera_pose_in_paper

from cli_runner import run_cli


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
    assert "after calibration" in result.stdout
    calibrated = load_scenario(out).camera.calibration_error
    default = Scenario().camera.calibration_error
    assert max(map(abs, calibrated.rotation_deg)) < max(map(abs, default.rotation_deg))


@pytest.mark.parametrize("args, expected", [
    (["--stations", "2"], "--stations"),
    (["--out", "."], "is a folder"),
])
def test_calibrate_bad_arguments(tmp_path, args, expected):
    argv = ["calibrate", "--out", str(tmp_path / "x.yaml"), *args]
    result = run_cli(*argv)
    assert result.returncode == 2
    assert expected in result.stderr and "Traceback" not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1 or "usage" in result.stderr


def test_a_calibration_error_beyond_the_mounting_is_refused(tmp_path):
    scenario = tmp_path / "bad.yaml"
    scenario.write_text("camera:\n  calibration_error:\n    translation_m: [0.5, 0, 0]\n")
    result = run_cli("calibrate", "--scenario", str(scenario), "--out",
                     str(tmp_path / "x.yaml"))
    assert result.returncode == 2
    assert "calibration_error.translation_m" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
