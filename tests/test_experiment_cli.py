"""`drake-catch experiment ...` and `drake-catch report`, run as a user runs them."""

import json
import re
import subprocess
import sys

import pytest

from drake_catch import __version__
from drake_catch.experiments.journal import Journal
from tests.cli_runner import assert_one_line_error, kill_after_records, run_cli, run_main

EXTRA_KEYS = {"job", "status", "pipeline", "param", "value", "version", "scenario_sha256",
              "weights_sha256"}


@pytest.fixture(scope="module")
def catch_rate_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("catch_rate")
    result = run_cli("experiment", "catch-rate", "--out", str(out), "--throws-per-distance", "1",
                     "--pipelines", "oracle", "colour+ekf", "--seed", "1000",
                     "--workers", "2", "--playbacks", "1")
    assert result.returncode == 0, result.stderr
    return out, result


@pytest.mark.slow
def test_catch_rate_writes_records_report_figure_and_playbacks(catch_rate_run):
    out, result = catch_rate_run
    records = Journal(out / "records.jsonl").load()
    assert len(records) == 4  # 2 pipelines x 2 distances x 1 throw
    assert sorted((r["pipeline"], r["seed"]) for r in records) == [
        ("colour+ekf", 1000), ("colour+ekf", 1001), ("oracle", 1000), ("oracle", 1001)]
    for record in records:
        assert record["status"] == "ok" and record["version"] == __version__
        assert len(record["scenario_sha256"]) == 64
    summary = json.loads((out / "summary.json").read_text())
    assert set(summary["pipelines"]) == {"oracle", "colour+ekf"}
    oracle = summary["pipelines"]["oracle"]
    assert oracle["throws"] == 2 and 0 <= oracle["catch_rate_95"][0] <= oracle["catch_rate_95"][1]
    report = (out / "report.md").read_text()
    assert "tuning block" in report and "| oracle | 5.12 m |" in report
    assert "![catch rate per pipeline](catch_rate.png)" in report
    assert (out / "catch_rate.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    pages = sorted((out / "playbacks").glob("*.html"))
    assert 1 <= len(pages) <= 2 and all(p.stat().st_size > 100_000 for p in pages)
    assert "oracle      " in result.stdout and "caught" in result.stdout
    assert "tuning block, not the held-out block" in result.stderr  # seeds 1000+: a note


@pytest.mark.slow
def test_a_record_holds_what_simulate_json_prints(catch_rate_run):
    out, _ = catch_rate_run
    record = next(r for r in Journal(out / "records.jsonl").load()
                  if r["pipeline"] == "colour+ekf" and r["seed"] == 1001)
    result = run_cli("simulate", "--seed", "1001", "--predictor", "ekf", "--json")
    simulated = json.loads(result.stdout)["throws"][0]
    assert set(record) - set(simulated) == EXTRA_KEYS
    assert {k: record[k] for k in simulated} == simulated


@pytest.mark.slow
def test_report_rebuilds_the_same_summary_without_simulating(catch_rate_run):
    out, _ = catch_rate_run
    before = (out / "summary.json").read_text()
    (out / "summary.json").unlink()
    (out / "report.md").unlink()
    result = run_cli("report", str(out))
    assert result.returncode == 0, result.stderr
    assert (out / "summary.json").read_text() == before
    assert "## Playbacks" in (out / "report.md").read_text()


@pytest.mark.slow
def test_a_rerun_of_a_finished_experiment_simulates_nothing(catch_rate_run):
    out, _ = catch_rate_run
    before = (out / "records.jsonl").read_bytes()
    result = run_cli("experiment", "catch-rate", "--out", str(out), "--throws-per-distance", "1",
                     "--pipelines", "oracle", "colour+ekf", "--seed", "1000",
                     "--playbacks", "0")
    assert result.returncode == 0, result.stderr
    assert (out / "records.jsonl").read_bytes() == before  # no throw appended
    assert "catch-rate: 100%" in result.stderr and "4/4" in result.stderr


def test_an_experiment_with_a_throw_error_exits_1_and_says_where_it_is(catch_rate_run,
                                                                       tmp_path):
    # A copy of the finished run whose journal holds one throw that raised: the re-run
    # reuses every record, reports the rest and exits 1 (not 0, not 2).
    import shutil

    out = tmp_path / "with_error"
    shutil.copytree(catch_rate_run[0], out)
    lines = (out / "records.jsonl").read_text().splitlines()
    record = json.loads(lines[0])
    record.update(status="error", outcome="error", caught=False, error="RuntimeError: diverged")
    (out / "records.jsonl").write_text("\n".join([json.dumps(record), *lines[1:]]) + "\n")
    result = run_main("experiment", "catch-rate", "--out", str(out), "--throws-per-distance",
                      "1", "--pipelines", "oracle", "colour+ekf", "--seed", "1000",
                      "--playbacks", "0", "-q")
    assert result.returncode == 1, result.stderr
    assert (f"drake-catch: 1 throws could not be simulated; their error records are in "
            f"{out / 'records.jsonl'}") in result.stderr
    # The throw that raised counts as not caught, in the summary as in the report.
    assert re.search(r"^oracle +caught 1/2 ", result.stdout, re.M), result.stdout
    assert re.search(r"^colour\+ekf +caught 2/2 ", result.stdout, re.M), result.stdout


@pytest.mark.slow
def test_tof_reports_the_papers_table(tmp_path):
    result = run_cli("experiment", "tof", "--out", str(tmp_path), "--throws-per-distance", "2",
                     "--seed", "1000", "--playbacks", "0")
    assert result.returncode == 0, result.stderr
    rows = json.loads((tmp_path / "summary.json").read_text())["time_of_flight_s"]
    assert set(rows) == {"5.12", "6.70"}
    for row in rows.values():
        assert row["throws"] == 2 and row["min"] <= row["p50"] <= row["max"]
        paper_min, _, paper_max = row["paper"]
        # Flight times are drawn from the paper's range (the launch solver hits them).
        assert paper_min - 0.02 <= row["min"] and row["max"] <= paper_max + 0.02
    assert "974 ms" in (tmp_path / "report.md").read_text()


@pytest.mark.slow
def test_sweep_runs_each_value_and_plots(tmp_path):
    result = run_cli("experiment", "sweep", "--out", str(tmp_path), "--param", "latency_s",
                     "--values", "0", "0.1", "--pipelines", "oracle", "--throws-per-distance", "1",
                     "--seed", "1000", "--playbacks", "0")
    assert result.returncode == 0, result.stderr
    records = Journal(tmp_path / "records.jsonl").load()
    assert sorted((r["value"], r["seed"]) for r in records) == [
        (0, 1000), (0, 1001), (0.1, 1000), (0.1, 1001)]
    assert len({r["scenario_sha256"] for r in records}) == 2
    assert (tmp_path / "sweep_latency_s.png").exists()
    assert "| latency_s | oracle |" in (tmp_path / "report.md").read_text()


@pytest.mark.slow
def test_latency_times_every_stage(tmp_path):
    result = run_cli("experiment", "latency", "--out", str(tmp_path), "--throws-per-distance", "1",
                     "--pipelines", "oracle", "colour+ekf", "--seed", "1000")
    assert result.returncode == 0, result.stderr
    stages = json.loads((tmp_path / "summary.json").read_text())["stages"]
    assert {"chain", "predictor (ekf)", "radar filter",
            "camera localiser (colour_filter)"} <= set(stages["colour+ekf"])
    chain, ekf = stages["colour+ekf"]["chain"], stages["colour+ekf"]["predictor (ekf)"]
    assert chain["calls"] == ekf["calls"] > 0 and chain["p50_s"] >= ekf["p50_s"] > 0
    assert "128-176 ms" in (tmp_path / "report.md").read_text()


@pytest.mark.slow
def test_an_experiment_killed_mid_way_resumes_without_losing_or_repeating(tmp_path):
    args = [sys.executable, "-m", "drake_catch", "experiment", "catch-rate", "--out",
            str(tmp_path), "--throws-per-distance", "3", "--pipelines", "oracle", "--seed", "1000",
            "--workers", "1", "--playbacks", "0"]
    journal = tmp_path / "records.jsonl"
    kept = kill_after_records(args, journal)
    assert 2 <= kept.count(b"\n") < 6
    result = subprocess.run(args, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    data = journal.read_bytes()
    assert data.startswith(kept[:kept.rindex(b"\n") + 1])  # nothing written is lost
    keys = [r["job"] for r in Journal(journal).load()]
    assert len(keys) == len(set(keys)) == 6  # nothing lost, nothing repeated


@pytest.mark.parametrize("args, fragment", [
    (["experiment", "catch-rate", "--out", "{out}", "--pipelines", "colour+kalman"],
     "unknown pipeline 'colour+kalman'"),
    (["experiment", "sweep", "--out", "{out}", "--param", "camera.exposure", "--values", "1"],
     "unknown parameter 'camera.exposure'"),
    (["experiment", "sweep", "--out", "{out}", "--param", "latency_s", "--values", "fast"],
     "--param latency_s: value 'fast', expected a number"),
    (["experiment", "sweep", "--out", "{out}", "--param", "camera.exposure_s", "--values",
      "-1"], "expected numbers >= 0"),
    (["experiment", "catch-rate", "--out", "{out}", "--throws-per-distance", "0"],
     "--throws-per-distance: expected a positive whole number, got 0"),
    (["experiment", "catch-rate", "--out", "{out}", "--ray", "127.0.0.1:9"],
     "--ray 127.0.0.1:9: no Ray cluster answers there"),
    (["experiment", "catch-rate", "--out", "{out}", "--ray", "nonsense"],
     "--ray nonsense: expected auto or HOST:PORT"),
    (["experiment", "catch-rate", "--out", "{out}/new", "--ray", "auto"],
     "--ray auto: cannot connect (Could not find any running Ray instance"),
    (["experiment", "tof", "--out", "/proc/version"], "--out /proc/version: is a file"),
    (["report", "{out}"], "no experiment.json; not an experiment folder"),
])
def test_bad_input_gets_one_line_and_exit_2(tmp_path, args, fragment):
    result = run_main(*[a.format(out=tmp_path) for a in args])
    assert_one_line_error(result, fragment)
    assert not (tmp_path / "records.jsonl").exists() and not (tmp_path / "new").exists()


@pytest.mark.slow
def test_a_folder_of_another_scenario_or_version_is_refused(catch_rate_run, tmp_path):
    out, _ = catch_rate_run
    before = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()}
    scenario = tmp_path / "other.yaml"
    scenario.write_text("throw:\n  aim_x_std_m: 0.2\n")
    base = ["experiment", "catch-rate", "--out", str(out), "--throws-per-distance", "1",
            "--pipelines", "oracle", "--seed", "1000"]
    result = run_cli(*base, "--scenario", str(scenario))
    assert_one_line_error(result, "holds results of another scenario")
    result = run_cli("experiment", "tof", "--out", str(out))
    assert_one_line_error(result, "holds results of another experiment ('catch-rate'")
    manifest = json.loads((out / "experiment.json").read_text())
    (out / "experiment.json").write_text(json.dumps({**manifest, "version": "0.0.1"}))
    result = run_cli(*base)
    assert_one_line_error(result, "holds results of another drake-catch version ('0.0.1'")
    (out / "experiment.json").write_bytes(before["experiment.json"])
    after = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()}
    assert after == before  # nothing already written was deleted or changed


@pytest.mark.slow
def test_simulate_shows_a_progress_bar_for_several_throws_also_with_json():
    result = run_cli("simulate", "--throws", "2", "--json")
    assert result.returncode == 0
    assert "simulate: 100%" in result.stderr and "2/2" in result.stderr
    json.loads(result.stdout)  # stdout stays one JSON object
