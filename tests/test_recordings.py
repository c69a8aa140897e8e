"""A lab's recorded throws as tracks (lab.recordings) and `identify-flight --recordings`:
simulated throws recorded as a D435 records (librealsense .db3), read back through the
colour filter, against what the filter saw in the cell."""

import math

import numpy as np
import pytest

from drake_catch.cell import build_cell
from drake_catch.contracts import CameraFrame, Sensor
from drake_catch.scenario import Scenario, load_scenario
from tests.cli_runner import assert_one_line_error, run_cli, run_main

pytestmark = pytest.mark.needs("realsense")
TUNING_SEEDS = (700, 701, 702)


def record_throws(folder, seeds, scenario: Scenario):
    """Each seeded throw's camera frames written as a recording; the cell's own tracks."""
    from drake_catch.hardware.realsense import write_recording

    cell = build_cell(scenario)
    camera, tracks = cell.camera_model, []
    for seed in seeds:
        frames = {}

        def keep(root, frames=frames):
            frame = camera.GetOutputPort("frame").Eval(camera.GetMyContextFromRoot(root))
            if isinstance(frame, CameraFrame):
                frames[frame.index] = frame

        cell.simulate(cell.sample_throw(scenario.throw.distances_m[seed % 2], seed),
                      observer=keep)
        write_recording(folder / f"throw_{seed}.db3", list(frames.values()), scenario.camera)
        tracks.append((min(f.capture_time_s for f in frames.values()),
                       cell.final_track(cell.simulator().get_context())))
    return tracks


def ekf_colour_no_radar() -> Scenario:
    scenario = Scenario()
    scenario.predictor.name = "ekf"
    scenario.perception.radar = False
    return scenario


def test_a_recorded_throw_gives_the_colour_filter_the_same_track(tmp_path):
    from drake_catch.lab.recordings import recorded_tracks

    scenario = ekf_colour_no_radar()
    ((first_s, live),) = record_throws(tmp_path, TUNING_SEEDS[:1], scenario)
    (replayed,) = recorded_tracks(scenario, tmp_path)
    seen = [d for d in live.detections if d.sensor == Sensor.CAMERA]
    again = [d for d in replayed.detections if d.sensor == Sensor.CAMERA]
    # librealsense's playback may lose the recording's first frame (RealSenseReader).
    assert len(seen) > 15 and len(seen) - 1 <= len(again) <= len(seen)
    pairs = list(zip(seen[len(seen) - len(again):], again))
    # Times count from the first frame read: the first recorded, or the second if lost.
    shift_s = pairs[0][0].capture_time_s - first_s - pairs[0][1].capture_time_s
    assert min(abs(shift_s), abs(shift_s - 1 / scenario.camera.fps)) < 2e-6
    for a, b in pairs:
        assert math.isclose(b.capture_time_s, a.capture_time_s - first_s - shift_s,
                            abs_tol=2e-6)
        # Depth crosses in 1 mm steps.
        assert np.linalg.norm(np.subtract(a.position_m, b.position_m)) < 0.005


def test_recordings_that_are_not_there_are_named():
    assert_one_line_error(run_main("identify-flight", "--out", "/tmp/x.yaml",
                                   "--recordings", "/nonexistent/folder"),
                          "/nonexistent/folder: no such folder of recordings")


def test_a_folder_without_recordings_is_named(tmp_path):
    assert_one_line_error(run_main("identify-flight", "--out", str(tmp_path / "x.yaml"),
                                   "--recordings", str(tmp_path)), "no recordings (*.db3)")


@pytest.mark.slow
def test_identify_flight_on_recordings_writes_the_flight_they_show(tmp_path):
    scenario = ekf_colour_no_radar()
    folder = tmp_path / "throws"
    folder.mkdir()
    record_throws(folder, TUNING_SEEDS, scenario)
    out = tmp_path / "lab.yaml"
    result = run_cli("identify-flight", "--recordings", str(folder), "--out", str(out))
    assert result.returncode == 0, result.stderr
    assert "from 3 of 3 throws" in result.stdout
    identified = load_scenario(out)
    assert out.read_text().startswith(f"# predictor.ekf from `drake-catch identify-flight "
                                      f"--recordings {folder}`")
    # The simulated Piglet's drag is the nominal one: the fit finds it within 15 %.
    from drake_catch.world.aerodynamics import nominal_drag_per_m
    nominal = nominal_drag_per_m(scenario)
    assert abs(identified.predictor.ekf.drag_per_m - nominal) < 0.15 * nominal


def record_stations(folder, scenario: Scenario, count: int = 12, frames: int = 3):
    """Piglet on a stand at `count` surveyed stations, each recorded as a D435 records."""
    import dataclasses

    from pydrake.math import RigidTransform, RollPitchYaw
    from pydrake.multibody.math import SpatialVelocity

    from drake_catch.frames import X_WP
    from drake_catch.hardware.realsense import write_recording
    from drake_catch.lab.calibration import survey_stations
    from drake_catch.seeding import seed_all
    from drake_catch.world.mounting import camera_mount

    cell = build_cell(scenario)
    context = cell.diagram.CreateDefaultContext()
    seed_all(cell.diagram, context, 5)
    plant_context = cell.plant.GetMyMutableContextFromRoot(context)
    camera_context = cell.camera_model.GetMyContextFromRoot(context)
    rng = np.random.default_rng(5)
    lines = ["station,x_m,y_m,z_m"]
    for k, point in enumerate(survey_stations(camera_mount(scenario.camera), count, rng)):
        cell.plant.SetFreeBodyPose(plant_context, cell.piglet, X_WP @ RigidTransform(
            RollPitchYaw(rng.uniform(-np.pi, np.pi, 3)).ToRotationMatrix(), point))
        cell.plant.SetFreeBodySpatialVelocity(plant_context, cell.piglet, SpatialVelocity.Zero())
        write_recording(folder / f"s{k}.db3", [dataclasses.replace(
            cell.camera_model.render_frame(camera_context, frames * k + i),
            capture_time_s=i / 30, index=i) for i in range(frames)], scenario.camera)
        lines.append(f"s{k},{point[0]:.4f},{point[1]:.4f},{point[2]:.4f}")
    (folder / "stations.csv").write_text("\n".join(lines) + "\n")


def test_calibrate_on_station_recordings_finds_the_cameras_true_pose(tmp_path):
    from drake_catch.scenario import CalibrationErrorConfig
    scenario = ekf_colour_no_radar()
    scenario.camera.calibration_error = CalibrationErrorConfig(
        translation_m=[0.03, -0.02, 0.015], rotation_deg=[0.8, -0.6, 0.4])
    record_stations(tmp_path, scenario)
    given = tmp_path / "given.yaml"
    from drake_catch.scenario import dump_scenario
    given.write_text(dump_scenario(scenario))
    out = tmp_path / "calibrated.yaml"
    result = run_main("calibrate", "--scenario", str(given), "--recordings", str(tmp_path),
                      "--out", str(out))
    assert result.returncode == 0, result.stderr
    used = int(result.stdout.split("fits ")[1].split(" stations")[0])
    assert 8 <= used <= 12  # a station can fall out of the view or the depth range
    # The stations were rendered from the true mount: the pose found is much nearer it
    # than the believed one (3.9 cm, 0.8 deg off).
    error = load_scenario(out).camera.calibration_error
    assert np.linalg.norm(error.translation_m) < 0.5 * np.linalg.norm([0.03, -0.02, 0.015])
    assert max(abs(v) for v in error.rotation_deg) < 0.5 * 0.8


def test_station_files_that_do_not_fit_are_named(tmp_path):
    out = str(tmp_path / "x.yaml")
    assert_one_line_error(run_main("calibrate", "--recordings", str(tmp_path), "--out", out),
                          "stations.csv: no such file")
    (tmp_path / "stations.csv").write_text("name,x,y,z\n")
    assert_one_line_error(run_main("calibrate", "--recordings", str(tmp_path), "--out", out),
                          "expected station, x_m, y_m, z_m")
    (tmp_path / "stations.csv").write_text("station,x_m,y_m,z_m\na,0,0.5,three\n")
    assert_one_line_error(run_main("calibrate", "--recordings", str(tmp_path), "--out", out),
                          "stations.csv:2: a station's x_m, y_m, z_m must be numbers")
    (tmp_path / "stations.csv").write_text("station,x_m,y_m,z_m\na,0,0.5,3\n")
    assert_one_line_error(run_main("calibrate", "--recordings", str(tmp_path), "--out", out),
                          "no recording a.db3")
    assert_one_line_error(run_main("calibrate", "--recordings", str(tmp_path), "--out", out,
                                   "--radar-throws", "3"), "--radar-throws with --recordings")


# The radar against the camera, from a lab's LCM log of throws.

HOST_EPOCH_US = 1_760_000_000_000_000  # a host clock's microseconds, as a log holds them


def log_throws(path, seeds, scenario: Scenario):
    """Seeded throws' camera and radar frames as lcm-logger logs the bridge's channels."""
    import dataclasses

    import lcm

    from drake_catch.hardware.messages import (
        CAMERA_CHANNEL,
        RADAR_CHANNEL,
        camera_frame_message,
        radar_frame_message,
    )

    cell = build_cell(scenario)
    camera, radar = cell.camera_model, cell.diagram.GetSubsystemByName("radar")
    log, tracks, start_s = lcm.EventLog(str(path), "w", overwrite=True), [], 0.0
    for seed in seeds:
        frames, radar_frames = {}, {}

        def keep(root, frames=frames, radar_frames=radar_frames):
            frame = camera.GetOutputPort("frame").Eval(camera.GetMyContextFromRoot(root))
            if isinstance(frame, CameraFrame):
                frames[frame.index] = frame
            seen = radar.GetOutputPort("radar_frame").Eval(radar.GetMyContextFromRoot(root))
            if seen.index >= 0:
                radar_frames[seen.index] = seen

        cell.simulate(cell.sample_throw(scenario.throw.distances_m[seed % 2], seed),
                      observer=keep)
        tracks.append(cell.final_track(cell.simulator().get_context()))
        for frame in sorted([*frames.values(), *radar_frames.values()],
                            key=lambda f: f.capture_time_s):
            shifted = dataclasses.replace(frame, capture_time_s=start_s + frame.capture_time_s
                                          + HOST_EPOCH_US / 1e6)
            channel, encode = ((CAMERA_CHANNEL, camera_frame_message)
                               if isinstance(frame, CameraFrame)
                               else (RADAR_CHANNEL, radar_frame_message))
            log.write_event(round(shifted.capture_time_s * 1e6), channel,
                            encode(shifted).encode())
        start_s += 10.0  # the next throw ten seconds later
    log.close()
    return tracks


@pytest.mark.needs("lcmlog")
def test_a_logged_throw_gives_both_filters_the_same_detections(tmp_path):
    from drake_catch.lab.recordings import frames_from_lcm_log, tracks_from_frames

    scenario = Scenario()
    scenario.predictor.name = "ekf"
    (live,) = log_throws(tmp_path / "throws.lcmlog", TUNING_SEEDS[:1], scenario)
    camera_frames, radar_frames = frames_from_lcm_log(tmp_path / "throws.lcmlog")
    replayed = max(tracks_from_frames(scenario, camera_frames, radar_frames),
                   key=lambda track: len(track.detections))
    first_s = min(f.capture_time_s for f in [*camera_frames, *radar_frames])
    assert first_s == 0.0
    for sensor in (Sensor.CAMERA, Sensor.RADAR):
        seen = [d for d in live.detections if d.sensor == sensor]
        again = [d for d in replayed.detections if d.sensor == sensor]
        assert len(seen) > 5 and abs(len(again) - len(seen)) <= 1, sensor
        offset = seen[0].capture_time_s - again[0].capture_time_s
        for a, b in zip(seen, again):
            assert math.isclose(a.capture_time_s - b.capture_time_s, offset, abs_tol=2e-6)
            assert np.linalg.norm(np.subtract(a.position_m, b.position_m)) < 0.01


@pytest.mark.needs("lcmlog")
def test_logs_that_are_not_there_or_hold_no_sensors_are_named(tmp_path):
    import lcm

    out = str(tmp_path / "x.yaml")
    assert_one_line_error(run_main("calibrate", "--radar-log", str(tmp_path / "no.lcmlog"),
                                   "--out", out), "no.lcmlog: no such LCM log")
    log = lcm.EventLog(str(tmp_path / "other.lcmlog"), "w", overwrite=True)
    log.write_event(0, "SOMETHING_ELSE", b"x")
    log.close()
    assert_one_line_error(run_main("calibrate", "--radar-log", str(tmp_path / "other.lcmlog"),
                                   "--out", out), "no DRAKE_CATCH_D435 or DRAKE_CATCH_IWR1443")


@pytest.mark.slow
@pytest.mark.needs("lcmlog")
def test_calibrate_on_a_log_of_throws_finds_the_radars_true_pose(tmp_path):
    from drake_catch.scenario import CalibrationErrorConfig, dump_scenario

    scenario = Scenario()
    scenario.predictor.name = "ekf"
    scenario.camera.calibration_error = CalibrationErrorConfig()  # the camera calibrated
    scenario.radar.calibration_error = CalibrationErrorConfig(
        translation_m=[0.05, -0.03, 0.04], rotation_deg=[3.0, -2.0, 2.5])
    log_throws(tmp_path / "throws.lcmlog", range(710, 718), scenario)
    given = tmp_path / "given.yaml"
    given.write_text(dump_scenario(scenario))
    out = tmp_path / "calibrated.yaml"
    result = run_cli("calibrate", "--scenario", str(given), "--radar-log",
                     str(tmp_path / "throws.lcmlog"), "--out", str(out))
    assert result.returncode == 0, result.stderr
    error = load_scenario(out).radar.calibration_error
    # The same throws calibrated in the simulator, from the cell's own tracks: the log's
    # replay gives the same fit, and both turn the radar 3 degrees nearer its true pose.
    from drake_catch.lab.calibration import calibrate_radar
    simulated = calibrate_radar(scenario, throws=8, seed=710).residual_error
    np.testing.assert_allclose(error.translation_m, simulated.translation_m, atol=1e-3)
    np.testing.assert_allclose(error.rotation_deg, simulated.rotation_deg, atol=0.01)
    assert max(abs(v) for v in error.rotation_deg) < 1.0
