"""`drake-catch experiment compare`: entries on the same throws, reused records checked."""

import json

import pytest
import yaml

from drake_catch.experiments.journal import Journal
from drake_catch.experiments.plans import plan_jobs
from drake_catch.experiments.statistics import paired_comparisons, sign_test
from drake_catch.experiments.verification import same_throw
from tests.cli_runner import assert_one_line_error, run_cli

pytestmark = pytest.mark.slow  # minutes of simulation: CI's slow stage

SAFETY_OFF = "judge:\n  robot_safety: false\n"


@pytest.fixture(scope="module")
def earlier_run(tmp_path_factory):
    """An earlier catch-rate run: the oracle on seeds 1000-1001, the default scenario."""
    out = tmp_path_factory.mktemp("earlier")
    result = run_cli("experiment", "catch-rate", "--out", str(out), "--throws-per-distance", "1",
                     "--pipelines", "oracle", "--seed", "1000", "--workers", "2",
                     "--playbacks", "0")
    assert result.returncode == 0, result.stderr
    return out


def compare(out, reuse, scenario_dir, *extra):
    safety_off = scenario_dir / "safety_off.yaml"
    safety_off.write_text(SAFETY_OFF)
    # One worker: the earlier run's two cover the process pool, and each worker costs a
    # Python start with drake and torch imported.
    return run_cli("experiment", "compare", "--out", str(out), "--throws-per-distance", "1",
                   "--seed", "1000", "--workers", "1",
                   "--entry", "oracle", "oracle", "default",
                   "--entry", "oracle, safety off", "oracle", str(safety_off),
                   "--reuse", str(reuse), "--verify", "1", *extra)


def test_compare_reuses_reproduced_records_and_simulates_the_rest(earlier_run, tmp_path):
    out = tmp_path / "compare"
    result = compare(out, earlier_run, tmp_path)
    assert result.returncode == 0, result.stderr
    stored = {(r["seed"]): r for r in Journal(earlier_run / "records.jsonl").load()}
    records = Journal(out / "records.jsonl").load()
    assert sorted(r["job"] for r in records) == [
        "oracle, safety off|5.120|1000", "oracle, safety off|6.700|1001",
        "oracle|5.120|1000", "oracle|6.700|1001"]
    for record in records:
        if record["entry"] == "oracle":  # the same scenario: taken from the earlier run
            assert record["reused_from"].startswith(earlier_run.name)
            original = stored[record["seed"]]
            assert {k: v for k, v in record.items() if k not in ("job", "entry", "reused_from")
                    } == {k: v for k, v in original.items() if k != "job"}
        else:  # another scenario (the safety layer off): simulated here
            assert "reused_from" not in record and record["pipeline"] == "oracle"
    checked = Journal(out / "verification.jsonl").load()
    assert [r["job"] for r in checked] == ["oracle|5.120|1000"]  # --verify 1: one throw
    summary = json.loads((out / "summary.json").read_text())
    assert summary["kind"] == "compare" and set(summary["pipelines"]) == {
        "oracle", "oracle, safety off"}
    assert summary["verification"] == {"oracle": {"reproduced": 1, "checked": 1}}
    [pair] = summary["sign_tests"]
    assert pair["first"] == "oracle" and pair["throws"] == 2
    report = (out / "report.md").read_text()
    assert "| oracle, safety off | both |" in report and "### The entries" in report
    assert "judge.robot_safety per entry: oracle on; oracle, safety off off" in report
    assert "<summary>oracle, safety off:" in report
    # A re-run finds everything done and simulates nothing.
    before = (out / "records.jsonl").read_bytes()
    again = compare(out, earlier_run, tmp_path)
    assert again.returncode == 0, again.stderr
    assert (out / "records.jsonl").read_bytes() == before


def test_a_later_comparison_reuses_an_earlier_comparisons_entries(earlier_run, tmp_path):
    first = tmp_path / "first"
    result = compare(first, earlier_run, tmp_path)
    assert result.returncode == 0, result.stderr
    # Other labels, the same pipelines and scenarios: every record comes from `first`.
    safety_off = tmp_path / "safety_off.yaml"
    later = tmp_path / "later"
    result = run_cli("experiment", "compare", "--out", str(later), "--throws-per-distance", "1",
                     "--seed", "1000", "--workers", "1",
                     "--entry", "plain", "oracle", "default",
                     "--entry", "no safety", "oracle", str(safety_off),
                     "--reuse", str(first), "--verify", "1")
    assert result.returncode == 0, result.stderr
    assert "no safety: " in result.stderr and "entry oracle, safety off: 2 records" in result.stderr
    sources = {r["job"]: r["reused_from"] for r in Journal(later / "records.jsonl").load()}
    assert sources == {
        "plain|5.120|1000": f"{earlier_run.name} (drake-catch {_version()}) via first",
        "plain|6.700|1001": f"{earlier_run.name} (drake-catch {_version()}) via first",
        "no safety|5.120|1000": f"first (drake-catch {_version()})",
        "no safety|6.700|1001": f"first (drake-catch {_version()})"}
    assert len(Journal(later / "verification.jsonl").load()) == 2  # one per entry


def _version() -> str:
    from drake_catch import __version__
    return __version__


def test_records_of_a_default_that_changed_since_are_not_reused(tmp_path):
    """A run made with the rigid cup, whose stored scenario predates the basket_mount key
    (as 0.7.0's did): today's default (the sprung basket) fills it in, the scenario hashes
    match, and only the re-simulated sample shows that these are not today's throws (the
    safety layer on: the rigid cup's catch was a reflex, the sprung basket's a catch)."""
    rigid = tmp_path / "rigid.yaml"
    rigid.write_text("robot:\n  basket_mount:\n    kind: rigid\n")
    old = tmp_path / "old"
    result = run_cli("experiment", "catch-rate", "--out", str(old), "--throws-per-distance", "1",
                     "--pipelines", "oracle", "--seed", "1000", "--workers", "1",
                     "--playbacks", "0", "--scenario", str(rigid))
    assert result.returncode == 0, result.stderr
    manifest = json.loads((old / "experiment.json").read_text())
    stored = yaml.safe_load(manifest["scenario_yaml"])
    del stored["robot"]["basket_mount"]
    manifest["scenario_yaml"] = yaml.safe_dump(stored, sort_keys=False)
    (old / "experiment.json").write_text(json.dumps(manifest))
    out = tmp_path / "compare"
    result = compare(out, old, tmp_path)
    assert result.returncode == 0, result.stderr
    assert "predates" in result.stderr and "robot.basket_mount.kind" in result.stderr
    assert "oracle: 1 of 1 re-simulated throws differ from the stored records" in result.stderr
    assert all("reused_from" not in r for r in Journal(out / "records.jsonl").load())


def test_plan_keys_entries_apart_even_with_one_pipeline():
    entry = {"pipeline": "oracle", "scenario_yaml": ""}
    manifest = {"kind": "compare", "scenario_yaml": "", "settings": {
        "first_seed": 7, "throws": 2,
        "entries": [{**entry, "label": "a"}, {**entry, "label": "b"}]}}
    jobs = plan_jobs(manifest)
    assert len({job.key for job in jobs}) == len(jobs) == 8
    assert [job.seed for job in jobs[:4]] == [7, 8, 9, 10]
    assert {job.label for job in jobs} == {"a", "b"}


def test_sign_test_is_the_exact_binomial():
    assert sign_test(0, 0) == 1.0
    assert sign_test(5, 0) == pytest.approx(2 / 2 ** 5)  # all five discordant one way
    assert sign_test(3, 1) == pytest.approx(2 * (1 + 4) / 16)  # P(<= 1 of 4) twice
    assert sign_test(2, 2) == pytest.approx(1.0)


def test_paired_comparisons_pair_throws_by_distance_and_seed():
    def record(entry, seed, caught):
        return {"entry": entry, "seed": seed, "distance_m": 5.12, "caught": caught}
    records = [record("a", 1, True), record("a", 2, True), record("a", 3, False),
               record("b", 1, False), record("b", 2, True), record("b", 3, True),
               record("b", 4, True)]  # seed 4: only b ran it, so it does not count
    pairs = paired_comparisons(records, ["a", "b"])
    assert pairs[("a", "b")] == {"throws": 3, "only_first": 1, "only_second": 1,
                                 "p_value": 1.0}
    assert pairs[("b", "a")]["only_first"] == 1


def test_same_throw_allows_another_cpus_rounding_but_not_another_pipeline():
    a = {"job": "x", "version": "0.1", "caught": False, "outcome": "left_basket",
         "final_intercept_xy_m": [-0.132, 0.133], "detections_camera": 20,
         "time_to_goal_s": None, "peak_external_torque_nm": [5.9, 11.7, 8.9]}
    # Another CPU: the estimate to 1e-8, one camera detection more at the edge of view,
    # and after the toy hit the rim another kind of miss and other peaks (a real pair).
    b = {**a, "job": "y", "version": "0.2", "outcome": "floor",
         "final_intercept_xy_m": [-0.13200001, 0.133], "detections_camera": 21,
         "peak_external_torque_nm": [7.3, 6.6, 10.9]}
    assert same_throw(a, b) == []
    # Another localiser or predictor, another catch, or a goal reached where it was not.
    assert same_throw(a, {**b, "final_intercept_xy_m": [-0.10, 0.15]}) == [
        "final_intercept_xy_m"]
    assert same_throw(a, {**b, "caught": True}) == ["caught"]
    assert same_throw(a, {**b, "time_to_goal_s": 0.5}) == ["time_to_goal_s"]
    assert same_throw(a, {**b, "detections_camera": 15}) == ["detections_camera"]
    assert same_throw(a, {k: v for k, v in b.items() if k != "detections_camera"}) == [
        "detections_camera"]


@pytest.mark.parametrize("entries, extra, fragment", [
    ([["a", "oracle", "default"], ["a", "colour+ekf", "default"]], [],
     "--entry a: the label is given twice"),
    ([["a|b", "oracle", "default"]], [], "a label must be non-empty and without '|'"),
    ([["a", "colour+kalman", "default"]], [], "--entry a: unknown pipeline 'colour+kalman'"),
    ([["a", "oracle", "missing.yaml"]], [], "--entry a: missing.yaml: no such scenario file"),
    ([["a", "oracle", "default"], ["b", "oracle", "{dir}/far.yaml"]], [],
     "--entry b: its scenario's throw differs from that of --entry a"),
    ([["a", "oracle", "default"]], ["--reuse", "{dir}"], "no records.jsonl; not an experiment"),
    ([["a", "oracle", "default"]], ["--verify", "0"], "--verify: expected a positive whole"),
])
def test_bad_input_gets_one_line_and_exit_2(tmp_path, entries, extra, fragment):
    (tmp_path / "far.yaml").write_text("throw:\n  distances_m: [4.0, 7.0]\n")
    args = ["experiment", "compare", "--out", str(tmp_path / "out")]
    for entry in entries:
        args += ["--entry", *[e.format(dir=tmp_path) for e in entry]]
    result = run_cli(*args, *[e.format(dir=tmp_path) for e in extra])
    assert_one_line_error(result, fragment)
    assert not (tmp_path / "out").exists()


def test_records_name_the_weights_and_other_weights_are_not_reused(tmp_path):
    import hashlib

    from drake_catch.experiments.compare import reusable_records
    from drake_catch.experiments.manifest import new_manifest
    from drake_catch.experiments.pipelines import apply_pipeline
    from drake_catch.experiments.records import scenario_sha256, weights_sha256
    from drake_catch.networks.weights import DEFAULT_WEIGHTS
    from drake_catch.scenario import Scenario, dump_scenario

    scenario = apply_pipeline(Scenario(), "colour+cnn")
    shipped = hashlib.sha256(DEFAULT_WEIGHTS["predictor"].read_bytes()).hexdigest()
    assert weights_sha256(scenario) == {"predictor": shipped}
    assert weights_sha256(apply_pipeline(Scenario(), "cnn_mask+ekf")) == {
        "segmenter": hashlib.sha256(DEFAULT_WEIGHTS["segmenter"].read_bytes()).hexdigest()}
    assert weights_sha256(apply_pipeline(Scenario(), "oracle")) == {}
    manifest = new_manifest("catch-rate", dump_scenario(Scenario()), "", pipelines=[
        "colour+cnn"], throws=1, first_seed=1000, values=None)
    (tmp_path / "experiment.json").write_text(json.dumps(manifest))

    def records(weights):
        return "".join(json.dumps({
            "job": f"colour+cnn|{d:.3f}|{seed}", "status": "ok", "pipeline": "colour+cnn",
            "seed": seed, "distance_m": d, "caught": True, "weights_sha256": weights}) + "\n"
            for d, seed in ((5.12, 1000), (6.7, 1001)))
    (tmp_path / "records.jsonl").write_text(records({"predictor": "0" * 64}))
    found, reason = reusable_records(tmp_path, "colour+cnn", scenario_sha256(scenario))
    assert found == {} and reason == "other networks' weights"
    (tmp_path / "records.jsonl").write_text(records({"predictor": shipped}))
    found, reason = reusable_records(tmp_path, "colour+cnn", scenario_sha256(scenario))
    assert sorted(found) == [(5.12, 1000), (6.7, 1001)] and reason.startswith("2 records")
