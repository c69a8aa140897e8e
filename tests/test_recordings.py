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
    assert len(seen) > 15 and len(again) == len(seen)
    for a, b in zip(seen, again):
        # Times count from the recording's first frame; depth crosses in 1 mm steps.
        assert math.isclose(b.capture_time_s, a.capture_time_s - first_s, abs_tol=2e-6)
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
