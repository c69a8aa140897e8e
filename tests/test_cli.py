"""The drake-catch command, run as a user runs it."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from drake_catch.judge import ThrowOutcome
from tests.cli_runner import assert_one_line_error, run_cli, run_main
from tests.playback_pages import decoded_commands


@pytest.fixture(scope="module")
def two_throws_json():
    result = run_cli("simulate", "--throws", "2", "--seed", "3", "--json")
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)


def test_json_output_schema(two_throws_json):
    data = two_throws_json
    assert set(data) >= {"catch_rate", "throws", "scenario"}
    assert [t["seed"] for t in data["throws"]] == [3, 4]
    # Seeds alternate between the paper's two distances.
    assert [t["distance_m"] for t in data["throws"]] == [6.70, 5.12]
    for throw in data["throws"]:
        assert isinstance(throw["caught"], bool)
        assert isinstance(throw["miss_distance_m"], float)
        assert isinstance(throw["time_of_flight_s"], float)
        assert set(ThrowOutcome.__dataclass_fields__) <= set(throw)
    assert data["catch_rate"] == sum(t["caught"] for t in data["throws"]) / 2


@pytest.mark.slow
def test_a_seed_reproduces_a_throw_of_a_batch(two_throws_json):
    result = run_cli("simulate", "--seed", "4", "--json")
    single = json.loads(result.stdout)["throws"][0]
    assert single == two_throws_json["throws"][1]


def test_human_summary_and_distance(tmp_path):
    html = tmp_path / "throw.html"
    result = run_cli("simulate", "--distance", "4.5", "--seed", "2", "--predictor", "oracle",
                     "--html", str(html))
    assert result.returncode == 0, result.stderr
    lines = result.stdout.strip().splitlines()
    assert lines[0].startswith("throw 1/1  seed 2") and "4.50 m" in lines[0]
    assert lines[1].startswith("catch rate: ")
    assert html.stat().st_size > 100_000


@pytest.mark.slow
def test_a_throw_is_one_short_line_verbose_adds_its_details_quiet_leaves_the_rate(capsys):
    from drake_catch.commands import main

    assert main(["simulate", "--seed", "1", "--predictor", "ekf", "-v"]) == 0
    summary, details, rate, safety = capsys.readouterr().out.splitlines()
    assert summary.startswith("throw 1/1  seed 1") and len(summary) <= 100
    assert "6.70 m" in summary and "estimate off" in summary
    assert details.startswith("    flight ") and "detections camera" in details
    assert rate.startswith("catch rate: 1/1") and safety.startswith("robot safety on")
    assert main(["--quiet", "simulate", "--seed", "1"]) == 0
    captured = capsys.readouterr()
    assert captured.out.splitlines()[0].startswith("catch rate: ") and captured.err == ""
    assert main(["simulate", "-q", "-v"]) == 2
    assert "--verbose and --quiet: choose one" in capsys.readouterr().err


@pytest.mark.slow
def test_several_throws_write_one_page_each(tmp_path):
    result = run_cli("simulate", "--throws", "2", "--html", str(tmp_path / "run.html"))
    assert result.returncode == 0, result.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run_seed0.html", "run_seed1.html"]


def test_scenario_file(tmp_path):
    scenario = tmp_path / "s.yaml"
    scenario.write_text("seed: 9\nthrow:\n  distances_m: [3.0]\n")
    result = run_cli("simulate", "--scenario", str(scenario), "--json")
    throw = json.loads(result.stdout)["throws"][0]
    assert (throw["seed"], throw["distance_m"]) == (9, 3.0)
    assert json.loads(result.stdout)["scenario"]["throw"]["distances_m"] == [3.0]


@pytest.mark.parametrize("args, fragment", [
    (["simulate", "--throws", "0"], "--throws: expected a positive whole number, got 0"),
    (["simulate", "--throws", "many"], "--throws: expected a whole number"),
    (["simulate", "--distance", "-3"], "--distance: expected 1.5 to 7.0 m"),
    (["simulate", "--distance", "1000"], "--distance: expected 1.5 to 7.0 m"),
    (["simulate", "--distance", "nan"], "--distance: expected 1.5 to 7.0 m"),
    (["simulate", "--seed", "-1"], "--seed: expected a whole number >= 0"),
    (["simulate", "--predictor", "crystal-ball"], "invalid choice: 'crystal-ball'"),
    (["simulate", "--scenario", "/nonexistent.yaml"], "/nonexistent.yaml: no such scenario"),
    (["simulate", "--html", "/nonexistent/dir/out.html"], "folder /nonexistent/dir does not"),
    (["simulate", "--bogus"], "unrecognized arguments: --bogus"),
    (["simulate", "--predictor", "ekf", "--localizer", "none"],
     "--predictor ekf needs a localiser: use --localizer colour, cnn or cnn_mask"),
    (["simulate", "--frames", "/tmp/x", "--localizer", "none"],
     "--frames draws the colour filter's mask: use --localizer colour"),
    (["simulate", "--localizer", "sonar"], "invalid choice: 'sonar'"),
    (["simulate", "--localizer", "cnn", "--localizer-weights", "/nonexistent.pt"],
     "/nonexistent.pt: no such file (expected a localizer weights file for input 4x120x160)"),
    (["simulate", "--predictor", "cnn", "--predictor-weights", "/nonexistent.pt"],
     "/nonexistent.pt: no such file (expected a predictor weights file for input 10x5)"),
    (["simulate", "--predictor-weights", "p.pt"], "--predictor-weights is for --predictor cnn"),
    (["simulate", "--localizer-weights", "l.pt"],
     "--localizer-weights is for --localizer cnn or cnn_mask"),
    (["simulate", "--localizer", "cnn_mask", "--localizer-weights", "/nonexistent.pt"],
     "/nonexistent.pt: no such file (expected a segmenter weights file for input 4x120x160)"),
    (["train", "predictor", "--data", "/tmp/x", "--weights", "/tmp/x.pt", "--window", "2"],
     "--window: expected a whole number >= 3, got 2"),
    (["evaluate-localizers", "--out", "/proc/version"],
     "--out /proc/version: is a file, expected a folder"),
    (["evaluate-localizers", "--out", "/tmp/x", "--name", "a/b"],
     "--name 'a/b': expected a file name"),
    (["dataset", "localization", "--out", "/tmp/x", "--samples", "2"],
     "--samples: expected at least 3"),
    (["dataset", "trajectories", "--out", "/tmp/x", "--throws", "ten"],
     "--throws: expected a whole number, got 'ten'"),
    (["dataset", "localization", "--out", "/tmp/x", "--labels", "guess"],
     "invalid choice: 'guess'"),
    (["dataset", "trajectories", "--out", "/proc/version"],
     "--out /proc/version: is a file, expected a folder"),
    (["train", "predictor", "--data", "/nonexistent", "--weights", "/tmp/p.pt"],
     "/nonexistent: no such dataset folder"),
    (["train", "predictor", "--data", "/tmp", "--weights", "/nonexistent/dir/p.pt"],
     "folder /nonexistent/dir does not exist"),
    (["train", "localizer", "--data", "/tmp", "--weights", "/tmp/p.pt", "--epochs", "0"],
     "--epochs: expected a positive number, got 0"),
])
def test_bad_input_gets_one_line_and_exit_2(args, fragment):
    result = run_main(*args)
    assert_one_line_error(result, fragment)
    assert result.stdout == ""


@pytest.mark.parametrize("args, commands", [
    ([], ["simulate", "diagram", "experiment", "evaluate-predictors"]),
    (["experiment"], ["catch-rate", "tof", "sweep", "compare", "latency"]),
])
def test_a_bare_command_answers_with_its_usage_and_exit_2(args, commands):
    result = run_cli(*args)
    assert result.returncode == 2 and result.stdout == ""
    assert result.stderr.startswith(f"usage: drake-catch {' '.join(args)}".rstrip())
    assert all(command in result.stderr for command in commands)
    assert "Traceback" not in result.stderr


def test_version():
    from drake_catch import __version__

    result = run_cli("--version")
    assert (result.returncode, result.stdout.strip()) == (0, f"drake-catch {__version__}")


@pytest.mark.parametrize("text, fragment", [
    ("bogus_key: 1\n", "unknown key 'bogus_key'"),
    ("throw:\n  release_y_m: high\n", "throw.release_y_m = 'high', expected a number"),
    ("judge:\n  collision_behavior:\n    upper_torque_thresholds: [35, 35, 32, 30, 29, 27, -1]\n",
     "expected 7 finite positive numbers"),
    ("controller:\n  cushion:\n    distance_m: 1.5\n",
     "controller.cushion.distance_m = 1.5, expected a travel in (0, 0.6] m"),
])
def test_bad_scenario_file_gets_one_line(tmp_path, text, fragment):
    scenario = tmp_path / "bad.yaml"
    scenario.write_text(text)
    result = run_cli("simulate", "--scenario", str(scenario))
    assert_one_line_error(result, fragment)
    assert str(scenario) in result.stderr


def test_unwritable_html_path(tmp_path):
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        if os.access(locked, os.W_OK):  # root ignores permissions: use a folder path instead
            result = run_cli("simulate", "--html", str(tmp_path))
            assert_one_line_error(result, "is a folder, expected a file path")
        else:
            result = run_cli("simulate", "--html", str(locked / "out.html"))
            assert_one_line_error(result, "not writable")
    finally:
        locked.chmod(0o700)


@pytest.mark.needs("dot")
def test_diagram_writes_dot_and_svg(tmp_path):
    result = run_cli("diagram", "--predictor", "ekf", "--out", str(tmp_path))
    assert result.returncode == 0, result.stderr
    dot = (tmp_path / "catching_cell.dot").read_text()
    for name in ("plant", "ekf_predictor", "velocity_controller", "differential_ik",
                 "joint_controller", "air_drag", "catch_judge", "rgbd_sensor", "camera_model",
                 "colour_filter", "radar", "radar_filter", "track", "thrower_figure"):
        assert name in dot
    assert (tmp_path / "catching_cell.svg").read_text().lstrip().startswith("<?xml")


@pytest.mark.slow
def test_sensor_pipeline_json_and_frames(tmp_path):
    frames = tmp_path / "frames"
    html = tmp_path / "throw.html"
    result = run_cli("simulate", "--localizer", "colour", "--predictor", "ekf", "--seed", "6",
                     "--frames", str(frames), "--html", str(html), "--json")
    assert result.returncode == 0, result.stderr
    throw = json.loads(result.stdout)["throws"][0]
    assert (throw["predictor"], throw["localizer"]) == ("ekf", "colour")
    assert throw["detections_camera"] > 5 and throw["detections_radar"] > 5
    assert isinstance(throw["final_intercept_error_m"], float)
    written = sorted(p.name for p in (frames / "seed6").iterdir())
    kinds = {name.split("_")[1] for name in written}
    assert kinds == {"colour.png", "depth.png", "mask.png"}
    assert len(written) >= 3 * 20  # a frame every 33 ms for the whole throw
    commands = decoded_commands(html.read_text())
    assert b"/drake_catch/detections/camera/" in commands
    assert b"/drake_catch/detections/radar/" in commands


@pytest.mark.slow
def test_python_example_runs():
    example = Path(__file__).resolve().parents[1] / "examples" / "catch_one_throw.py"
    result = subprocess.run([sys.executable, str(example)], capture_output=True, text=True,
                            timeout=600)
    assert result.returncode == 0, result.stderr
    assert "outcome: " in result.stdout and "last estimate: InterceptEstimate" in result.stdout


@pytest.mark.slow
def test_drake_info_lines_only_with_verbose(tmp_path):
    """Meshcat's "listening for connections" INFO line is Drake's, not the user's: it
    shows only with --verbose, which may come anywhere on the command line."""
    html = str(tmp_path / "p.html")
    quiet = run_cli("simulate", "--throws", "1", "--html", html)
    assert quiet.returncode == 0, quiet.stderr
    assert "Meshcat listening" not in quiet.stdout + quiet.stderr
    verbose = run_cli("simulate", "--throws", "1", "--html", html, "--verbose")
    assert verbose.returncode == 0, verbose.stderr
    assert "Meshcat listening" in verbose.stdout + verbose.stderr


@pytest.mark.slow
def test_the_robot_safety_example_judges_one_throw_three_ways():
    example = Path(__file__).resolve().parents[1] / "examples" / "robot_safety.py"
    result = subprocess.run([sys.executable, str(example)], capture_output=True, text=True,
                            timeout=600)
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert [line.split()[0] for line in lines] == ["rigid", "rigid", "sprung"]
    assert "reflex" in lines[0] and "caught" in lines[1] and "caught" in lines[2]
    assert "first limit broken: none" in lines[2]
