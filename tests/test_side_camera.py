"""The optional side camera: its mount, what it sees, the closed loop with it, bad input."""

import numpy as np
import pytest

from drake_catch.cell import build_cell
from drake_catch.contracts import Sensor
from drake_catch.scenario import Scenario, ScenarioError
from drake_catch.world.mounting import camera_mount
from tests.cli_runner import assert_one_line_error, run_cli
from tests.sensor_rig import make_camera_rig
from tests.simulation import without_robot_safety


def test_the_side_mount_looks_across_the_plane():
    """yaw -90 deg turns the view from +Z (the thrower) to -X: a point 1 m straight ahead
    of the side camera projects to the image centre; up in the paper is up in the image."""
    config = Scenario().side_camera
    X_PC = camera_mount(config)
    view_P = X_PC.rotation().matrix()[:, 2]
    np.testing.assert_allclose(view_P, [-1.0, 0.0, 0.0], atol=1e-12)
    ahead = X_PC.inverse() @ (np.asarray(config.position_m) + [-1.0, 0.0, 0.0])
    np.testing.assert_allclose(ahead, [0.0, 0.0, 1.0], atol=1e-12)
    up_in_image = X_PC.rotation().matrix().T @ np.array([0.0, 1.0, 0.0])
    assert up_in_image[1] < -0.99  # image y points down


def test_the_side_camera_locates_piglet_near_the_plane():
    """Piglet held still 1.45 m in front of the side camera, at the plane's depth: the
    colour filter finds it where it is, on the surface facing the camera (+X side)."""
    config = Scenario().side_camera
    config.calibration_error.translation_m = [0.0, 0.0, 0.0]
    config.calibration_error.rotation_deg = [0.0, 0.0, 0.0]
    truth = np.array([0.05, 0.45, -0.2])
    detection, _ = make_camera_rig(config).detect(truth)
    assert detection.sensor == Sensor.CAMERA  # the rig's localiser: main-camera labelled
    error = np.asarray(detection.position_m) - truth
    # Measured: (7.9, 0.7, 4.0) cm. Seen from the side, the median pink pixel lies on the
    # flank toward the camera (X) and toward the head, which sticks out along Z.
    assert 0.0 < error[0] < 0.10
    assert abs(error[1]) < 0.02
    assert abs(error[2]) < 0.06


@pytest.mark.slow
def test_a_throw_with_the_side_camera_fuses_its_detections():
    scenario = without_robot_safety(Scenario())
    scenario.perception.localizer, scenario.predictor.name = "colour", "ekf"
    scenario.perception.side_camera = True
    cell = build_cell(scenario)
    result = cell.simulate(cell.sample_throw(5.12, 1000))
    track = cell.final_track(cell.simulator().get_context())
    side = [d for d in track.detections if d.sensor == Sensor.SIDE_CAMERA]
    assert result.perception.detections_side_camera == len(side) > 5
    # It sees the end of the flight, which the main camera (pitched up at the origin) does
    # not: its first detections come after the main camera's last ones have begun to thin.
    last_main = max(d.capture_time_s for d in track.detections if d.sensor == Sensor.CAMERA)
    assert min(d.capture_time_s for d in side) < last_main + 0.1
    assert max(d.capture_time_s for d in side) > result.outcome.time_of_flight_s
    assert all(d.sensor_position_m is not None for d in side)


def test_the_side_camera_needs_the_colour_filter():
    scenario = Scenario()
    scenario.perception.localizer, scenario.predictor.name = "cnn", "ekf"
    scenario.perception.side_camera = True
    with pytest.raises(ScenarioError, match="side_camera = true needs perception.localizer"):
        build_cell(scenario)


def test_a_bad_side_camera_key_is_a_one_line_error(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("side_camera:\n  fps: 60\n  exposure_s: 0.02\n")
    result = run_cli("simulate", "--scenario", str(path), "--throws", "1")
    assert_one_line_error(result, "side_camera.exposure_s/depth_exposure_s")
