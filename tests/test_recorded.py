"""Predictors on recorded trajectories: file formats, free-flight search, crossings and
the predictors' errors, against throws integrated here by SciPy's DOP853."""

import json

import numpy as np
import pytest

from drake_catch.recorded.evaluation import Sampling, evaluate_flight, make_estimators
from drake_catch.recorded.flights import Plane, find_flights
from drake_catch.recorded.formats import RecordingError, read_recording
from tests.cli_runner import run_cli
from tests.recorded_files import (
    PLANE_X_M,
    lab_recording,
    two_throws,
    write_generic,
    write_motive,
    write_qualisys,
)

PLANE = Plane.parse(f"x={PLANE_X_M}")


@pytest.fixture(scope="module")
def lab():
    return lab_recording(two_throws())


def _paper_crossing(throw):
    """The lab's crossing in the paper frame: X = -y, Y = z (see flights.up_frame)."""
    return np.array([-throw.crossing_m[1], throw.crossing_m[2]])


@pytest.mark.parametrize("writer", [write_generic, write_motive, write_qualisys])
def test_each_format_gives_both_flights_and_their_exact_crossings(tmp_path, lab, writer):
    t, p, throws, releases = lab
    suffix = ".tsv" if writer is write_qualisys else ".csv"
    recording = read_recording(writer(tmp_path / f"throws{suffix}", t, p),
                               body=None if writer is write_generic else "piglet")
    flights = find_flights(recording, PLANE)
    assert len(flights) == 2
    for flight, throw, release in zip(flights, throws, releases):
        # The free flight starts within a filter window of the release.
        assert abs(flight.time_s[0] - release) < 0.08
        assert abs(flight.crossing_time_s - (release + throw.crossing_time_s)) < 1e-3
        assert np.allclose(flight.crossing_xy_m, _paper_crossing(throw), atol=1e-3)
        # The paper's frame: Y up, the toy coming toward -Z.
        assert np.all(np.diff(flight.position_m[:, 2]) < 0)


def test_the_auto_plane_lies_across_the_travel_near_the_end_of_the_flight(tmp_path, lab):
    t, p, _, _ = lab
    flights = find_flights(read_recording(write_generic(tmp_path / "a.csv", t, p)))
    for flight in flights:
        assert 0.02 < flight.time_s[-1] - flight.crossing_time_s < 0.08


def test_the_ekf_with_the_true_drag_predicts_the_crossing_the_ballistic_fit_does_not(lab):
    t, p, _, _ = lab
    from drake_catch.recorded.formats import Recording, Up
    flights = find_flights(Recording("lab", t, p, Up(2, 1.0)), PLANE)
    estimators = make_estimators(("ekf", "ballistic"), drag_per_m=0.06)
    sampling = Sampling(rate_hz=30.0, noise_m=0.002, lead_times_s=(0.1, 0.3))
    rng = np.random.default_rng(0)
    results = [evaluate_flight(f, estimators, sampling, rng) for f in flights]
    for result in results:
        assert result.errors_m["ekf"]["0.1"] < 0.02
        assert result.errors_m["ekf"]["0.3"] < 0.05
        # No drag in its model: it fits a drag-bent path with a parabola.
        assert result.errors_m["ballistic"]["0.1"] > max(0.05, 3 * result.errors_m["ekf"]["0.1"])


def test_a_short_gap_is_bridged_and_a_long_one_loses_the_flight(tmp_path, lab):
    t, p, throws, releases = lab
    p = p.copy()
    dt = t[1] - t[0]
    first = np.searchsorted(t, releases[0] + 0.3)
    p[first:first + 2] = np.nan  # 17 ms: bridged
    second = np.searchsorted(t, releases[1] + 0.2)
    # 0.7 s over the crossing: what is left of the second flight is too short to use.
    p[second:second + int(0.7 / dt)] = np.nan
    recording = read_recording(write_qualisys(tmp_path / "gaps.tsv", t, p), body="piglet")
    flights = find_flights(recording, PLANE)
    assert len(flights) == 1
    assert np.allclose(flights[0].crossing_xy_m, _paper_crossing(throws[0]), atol=1e-3)


@pytest.mark.parametrize("header, up_line, message", [
    ("t [s],x [m],y [m]", "# up: +z", "no column z"),
    ("t [s],x [in],y [m],z [m]", "# up: +z", "unit 'in', expected m or cm or mm"),
    ("t [s],x [m],y [m],z [m]", "# down: z", "which axis points up"),
    ("t [s],x [m],y [m],z [m]", "# up: +w", r"up axis .\+w., expected one of \+x"),
])
def test_malformed_generic_files_name_what_is_wrong(tmp_path, header, up_line, message):
    path = tmp_path / "bad.csv"
    path.write_text(f"{up_line}\n{header}\n0,1,2,3\n0.01,1,2,3\n")
    with pytest.raises(RecordingError, match=message):
        read_recording(path)


def test_lengths_in_millimetres_labelled_metres_are_found_out(tmp_path, lab):
    t, p, _, _ = lab
    path = write_generic(tmp_path / "mm.csv", t, p, header="t [ms],x [m],y [m],z [m]")
    with pytest.raises(RecordingError, match="1000 times gravity"):
        find_flights(read_recording(path))


def test_a_recording_without_a_free_flight_says_so(tmp_path):
    t = np.arange(0.0, 2.0, 0.01)
    p = np.column_stack([np.sin(t), np.cos(t), 1.0 + 0.1 * t])  # a hand waving
    with pytest.raises(RecordingError, match="no free flight found"):
        find_flights(read_recording(write_generic(tmp_path / "wave.csv", t, p)))


def test_a_recording_lost_in_a_nan_run_says_how_long(tmp_path, lab):
    t, p, _, releases = lab
    p = p.copy()
    p[np.searchsorted(t, releases[0] - 0.1):] = np.nan
    p[-1] = [1.0, 1.0, 1.0]
    with pytest.raises(RecordingError, match="not seen for up to"):
        find_flights(read_recording(write_generic(tmp_path / "nan.csv", t, p)))


def test_times_that_do_not_increase_are_an_error(tmp_path):
    path = tmp_path / "time.csv"
    path.write_text("# up: +z\nt [s],x [m],y [m],z [m]\n0,1,2,3\n0.02,1,2,3\n0.01,1,2,3\n")
    with pytest.raises(RecordingError, match="expected increasing times"):
        read_recording(path)


def test_a_file_without_the_body_asked_for_lists_what_it_has(tmp_path, lab):
    t, p, _, _ = lab
    path = write_motive(tmp_path / "m.csv", t[:10], p[:10])
    with pytest.raises(RecordingError, match="it has piglet, stick"):
        read_recording(path, body="ball")
    # Qualisys's first marker is a still wand: the error names the file's other markers.
    with pytest.raises(RecordingError, match=r"also has piglet \(choose one with --body\)"):
        find_flights(read_recording(write_qualisys(tmp_path / "q.tsv", t, p)))


@pytest.mark.slow
def test_the_command_writes_its_report_and_bad_input_exits_2(tmp_path, lab):
    t, p, _, _ = lab
    folder = tmp_path / "recordings"
    folder.mkdir()
    write_generic(folder / "a.csv", t, p)
    write_qualisys(folder / "b.tsv", t, p)
    out = tmp_path / "out"
    result = run_cli("evaluate-predictors", str(folder), "--out", str(out), "--plane",
                     f"x={PLANE_X_M}", "--body", "piglet", "--predictors", "ekf", "ballistic",
                     "--drag-per-m", "0.06", "--noise-m", "0.005", "--lead-s", "0.1", "0.3")
    assert result.returncode == 0, result.stderr
    data = json.loads((out / "results.json").read_text())
    assert len(data["flights"]) == 4
    rows = {(r["predictor"], r["lead_s"]): r for r in data["summary"]}
    assert rows[("ekf", 0.1)]["answered"] == 4 and rows[("ekf", 0.1)]["median_m"] < 0.03
    assert (out / "errors.png").stat().st_size > 0
    assert "| ekf | 0.1 | 4/4 |" in (out / "report.md").read_text()
    bad = tmp_path / "bad.csv"
    bad.write_text("# up: +z\nt [s],x [m],y [m]\n0,1,2\n")
    for args in ([str(bad)], [str(tmp_path / "missing.csv")], [str(folder), "--plane", "q=1"],
                 [str(folder), "--up", "+z", "--plane", "z=1"]):
        result = run_cli("evaluate-predictors", *args, "--out", str(out))
        assert result.returncode == 2, args
        assert len(result.stderr.strip().splitlines()) == 1, result.stderr
        assert "Traceback" not in result.stderr


def test_flights_are_found_through_a_millimetre_of_tracking_noise(tmp_path, lab):
    t, p, throws, _ = lab
    noisy = p + np.random.default_rng(3).normal(0.0, 0.001, p.shape)
    flights = find_flights(read_recording(write_generic(tmp_path / "n.csv", t, noisy)), PLANE)
    assert len(flights) == 2
    for flight, throw in zip(flights, throws):
        assert np.allclose(flight.crossing_xy_m, _paper_crossing(throw), atol=0.004)


def test_the_example_script_evaluates_its_synthetic_tennis_ball_throws():
    import subprocess
    import sys
    from pathlib import Path
    example = Path(__file__).resolve().parents[1] / "examples" / "evaluate_recorded_throws.py"
    result = subprocess.run([sys.executable, str(example)], capture_output=True, text=True,
                            timeout=600)
    assert result.returncode == 0, result.stderr
    assert "| ekf | 0.1 | 3/3 |" in result.stdout


def test_a_lab_folder_of_motive_takes_gives_every_flight_and_skips_a_take_without_one(
        tmp_path, lab, capsys):
    """As a lab exports them: sub-folders, Z up, several unlabeled markers per take, the
    ball on the third (the first still, the second on a person swaying), a take without a
    flight. No --up and no --body: the up axis comes from gravity, every marker is tried."""
    from drake_catch.commands import main
    from drake_catch.recorded.flights import estimate_up, take_flights
    from drake_catch.recorded.formats import read_recordings
    from tests.recorded_files import write_motive_take

    t, p, throws, _ = lab
    still = np.tile([0.5, 2.0, 0.9], (len(t), 1))
    sway = still + 0.05 * np.column_stack([np.sin(t), np.cos(t), 0 * t])
    root = tmp_path / "session"
    (root / "day1").mkdir(parents=True)
    (root / "day2").mkdir()
    markers = {"Unlabeled 1001": still, "Unlabeled 1002": sway, "Unlabeled 1003": p}
    write_motive_take(root / "day1" / "take_01.csv", t, markers)
    write_motive_take(root / "day2" / "take_02.csv", t, {**markers, "Unlabeled 1003": p + 0.0})
    empty = write_motive_take(root / "day2" / "take_03.csv", t,
                              {"Unlabeled 1001": still, "Unlabeled 1002": sway})

    recordings = read_recordings(root / "day1" / "take_01.csv")
    assert [r.up_declared for r in recordings] == [False] * 3
    assert str(estimate_up(recordings[2])) == "+z"  # Motive's default would be +y
    flights, reason = take_flights(recordings, PLANE)
    assert reason == "" and len(flights) == 2
    for flight, throw in zip(flights, throws):
        assert flight.source.endswith("(Unlabeled 1003)")
        assert np.allclose(flight.crossing_xy_m, _paper_crossing(throw), atol=1e-3)
    assert take_flights(read_recordings(empty), PLANE)[1].startswith(
        "no free flight in any of its 2 bodies or markers")

    out = tmp_path / "out"
    assert main(["evaluate-predictors", str(root), "--out", str(out), "--plane",
                 f"x={PLANE_X_M}", "--predictors", "ekf", "--drag-per-m", "0.06"]) == 0
    captured = capsys.readouterr()
    assert "4 flights from 2 of 3 takes (1 without a free flight, skipped)" in captured.out
    (skipped_line,) = captured.err.strip().splitlines()
    assert skipped_line.startswith(f"drake-catch: {empty}: skipped, no free flight")
    data = json.loads((out / "results.json").read_text())
    assert data["takes"] == {"files": 3, "with_flights": 2} and list(data["skipped"]) == [
        str(empty)]
    assert len(data["flights"]) == 4
    # None flies: one line, exit 2.
    assert main(["evaluate-predictors", str(empty), "--out", str(out)]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


def _evaluate(folder, out, *options) -> dict:
    from tests.cli_runner import run_main

    result = run_main("evaluate-predictors", str(folder), "--out", str(out), "--plane",
                      f"x={PLANE_X_M}", "--noise-m", "0", "--drag-per-m", "0.06", *options)
    assert result.returncode == 0, result.stderr
    return json.loads((out / "results.json").read_text())


def test_rate_latency_and_the_cnn_predictor_from_the_command(tmp_path, lab):
    t, p, _, _ = lab
    recording = write_generic(tmp_path / "a.csv", t, p)
    every = ("--predictors", "ekf", "ballistic", "cnn")
    late = _evaluate(recording, tmp_path / "late", *every, "--rate-hz", "60",
                     "--latency-s", "0.15", "--lead-s", "0.1")
    early = _evaluate(recording, tmp_path / "early", *every, "--rate-hz", "60",
                      "--lead-s", "0.25")
    slow = _evaluate(recording, tmp_path / "slow", "--predictors", "ekf", "--lead-s", "0.1")
    assert late["sampling"]["rate_hz"] == 60 and late["sampling"]["latency_s"] == 0.15
    for at_60, at_30 in zip(late["flights"], slow["flights"]):
        # One detection per sensor period over the free flight up to the crossing.
        assert abs(at_60["detections"] - 60 * at_60["duration_s"]) <= 1.5
        assert abs(at_30["detections"] - 30 * at_30["duration_s"]) <= 1.5
    # 100 ms ahead with 150 ms of latency sees exactly what 250 ms ahead without does.
    for with_latency, without in zip(late["flights"], early["flights"]):
        for name in ("ekf", "ballistic", "cnn"):
            assert with_latency["errors_m"][name]["0.1"] == without["errors_m"][name]["0.25"]
    # Noise-free samples of the EKF's own drag law: micrometres. The shipped CNN predictor
    # (trained on the simulated cell's throws) answers every flight, 21 and 30 cm off
    # these lab throws at 60 Hz, measured; the ballistic fit 14 and 15 cm.
    errors = {name: [f["errors_m"][name]["0.1"] for f in late["flights"]]
              for name in ("ekf", "ballistic", "cnn")}
    assert max(errors["ekf"]) < 1e-4
    assert all(e is not None and e <= 1.25 * 0.30 for e in errors["cnn"])
    assert all(e is not None and e <= 1.25 * 0.151 for e in errors["ballistic"])


def test_motive_lengths_in_centimetres_give_the_same_crossings(tmp_path, lab):
    t, p, throws, _ = lab
    metres = write_motive(tmp_path / "m.csv", t, p)
    text = metres.read_text().replace("Length Units,Meters", "Length Units,Centimeters")
    lines = text.splitlines()
    for i in range(7, len(lines)):  # the data rows: frame, time, then lengths
        cells = lines[i].split(",")
        lines[i] = ",".join(cells[:2] + [c if c == "" or 5 <= j <= 8 else
                                         f"{100 * float(c):.4f}"
                                         for j, c in enumerate(cells[2:], start=2)])
    centimetres = tmp_path / "cm.csv"
    centimetres.write_text("\n".join(lines) + "\n")
    flights = find_flights(read_recording(centimetres, body="piglet"), PLANE)
    assert len(flights) == 2
    for flight, throw in zip(flights, throws):
        assert np.allclose(flight.crossing_xy_m, _paper_crossing(throw), atol=1e-3)


def test_a_bad_recording_is_refused_by_its_path(tmp_path):
    from tests.cli_runner import assert_one_line_error, run_main

    bad = tmp_path / "bad.csv"
    bad.write_text("# up: +z\nt [s],x [m],y [m]\n0,1,2\n")
    assert_one_line_error(run_main("evaluate-predictors", str(bad), "--out",
                                   str(tmp_path / "out")), str(bad))
    missing = tmp_path / "missing.csv"
    assert_one_line_error(run_main("evaluate-predictors", str(missing), "--out",
                                   str(tmp_path / "out")), str(missing))
