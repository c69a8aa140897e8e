"""The batch engine, its journal, statistics, seed blocks and scenario parameters."""

import json
import os
from collections import Counter

import numpy as np
import pytest

from drake_catch.experiments.engine import run_jobs
from drake_catch.experiments.jobs import ThrowJob
from drake_catch.experiments.journal import Journal
from drake_catch.experiments.overrides import NAMED_PARAMETERS, set_parameter
from drake_catch.experiments.pipelines import PIPELINES, apply_pipeline, pipeline_of
from drake_catch.experiments.plans import plan_jobs
from drake_catch.experiments.statistics import summarise, wilson_interval
from drake_catch.scenario import Scenario, ScenarioError, dump_scenario, load_scenario
from drake_catch.seeds import HELD_OUT_START, block_name, seeds_per_distance

import engine_faults

YAML = dump_scenario(Scenario())


def jobs(seeds, pipeline="oracle"):
    return [ThrowJob(YAML, pipeline, 5.12, seed) for seed in seeds]


# --- statistics ---------------------------------------------------------------------
@pytest.mark.parametrize("k, n, low, high", [
    # Hand-computed: centre (p + z^2/2n) / (1 + z^2/n), half-width
    # z sqrt(p(1-p)/n + z^2/4n^2) / (1 + z^2/n), z = 1.959964.
    (16, 20, 0.58398, 0.91934),
    (26, 40, 0.49506, 0.77865),
    (0, 20, 0.0, 0.16113),
    (20, 20, 0.83887, 1.0),
    (1, 2, 0.09453, 0.90547),
])
def test_wilson_interval_against_hand_computed_values(k, n, low, high):
    assert wilson_interval(k, n) == pytest.approx((low, high), abs=2e-5)


def test_wilson_interval_edge_cases():
    assert wilson_interval(0, 0) == (0.0, 1.0)
    with pytest.raises(ValueError):
        wilson_interval(3, 2)
    # All or none caught: the bound is exactly 1 or 0. Rounding put 160/160's upper
    # bound a hair under the rate, and the report's error bar went negative (a crash).
    for n in range(1, 1001):
        assert wilson_interval(n, n)[1] == 1.0 and wilson_interval(0, n)[0] == 0.0
        assert wilson_interval(n, n)[0] <= 1.0 and wilson_interval(0, n)[1] >= 0.0


def test_summary_counts_outcomes_and_shares():
    records = [
        {"seed": 1, "caught": True, "outcome": "caught", "miss_distance_m": 0.01,
         "final_intercept_xy_m": [0, 0.3], "final_intercept_error_m": 0.02,
         "time_to_goal_s": 0.5, "time_of_flight_s": 1.0},
        {"seed": 2, "caught": False, "outcome": "floor", "miss_distance_m": 0.2,
         "final_intercept_xy_m": [0, 0.3], "final_intercept_error_m": 0.3,
         "time_to_goal_s": 1.2, "time_of_flight_s": 1.0},
        {"seed": 3, "caught": False, "outcome": "floor", "miss_distance_m": None,
         "final_intercept_xy_m": None, "final_intercept_error_m": None,
         "time_to_goal_s": None, "time_of_flight_s": 1.1},
        {"seed": 4, "caught": False, "outcome": "error", "status": "error"},
    ]
    s = summarise(records)
    assert (s["throws"], s["caught"], s["catch_rate"]) == (4, 1, 0.25)
    assert s["outcomes"] == {"caught": 1, "reflex": 0, "floor": 2, "left_basket": 0,
                             "timeout": 0, "error": 1}
    assert s["share_no_estimate"] == pytest.approx(1 / 3)
    assert s["share_goal_after_crossing"] == pytest.approx(1 / 3)
    assert s["miss_distance_m"]["p50"] == pytest.approx(0.105)
    assert s["seeds_missed"] == [2, 3, 4]


# --- seeds, pipelines, parameters, plans ---------------------------------------------
def test_seed_blocks_and_the_distance_rule():
    assert block_name(0) == block_name(9999) == "tuning"
    assert block_name(HELD_OUT_START) == "held-out" and block_name(50_000) == "unassigned"
    pairs = seeds_per_distance(100_000, 2, [5.12, 6.70])
    assert pairs == [(5.12, 100_000), (6.70, 100_001), (5.12, 100_002), (6.70, 100_003)]


def test_pipelines_set_localiser_and_predictor():
    for name, (localizer, predictor) in PIPELINES.items():
        scenario = apply_pipeline(Scenario(), name)
        assert (scenario.perception.localizer, scenario.predictor.name) == (localizer, predictor)
        assert pipeline_of(scenario) == name
    with pytest.raises(ScenarioError, match="unknown pipeline 'colour\\+kalman'"):
        apply_pipeline(Scenario(), "colour+kalman")


def test_named_and_dotted_parameters():
    s = set_parameter(Scenario(), "latency_s", 0.05)
    assert (s.predictor.latency.preset, s.predictor.latency.fixed_s) == ("fixed", 0.05)
    s = set_parameter(Scenario(), "calibration_error_scale", 2.0)
    assert s.camera.calibration_error.translation_m == pytest.approx([0.024, -0.016, 0.030])
    assert s.radar.calibration_error.rotation_deg == pytest.approx([-1.0, 1.4, -1.8])
    s = set_parameter(Scenario(), "depth_noise_scale", 0.5)
    assert s.camera.depth_subpixel == pytest.approx(0.04)
    s = set_parameter(Scenario(), "camera.exposure_s", 0)  # an int where a float is due
    assert s.camera.exposure_s == 0.0 and isinstance(s.camera.exposure_s, float)
    assert Scenario().camera.exposure_s == 0.010  # the input is not modified
    assert set(NAMED_PARAMETERS) >= {"latency_s", "depth_noise_scale", "exposure_s",
                                     "calibration_error_scale", "radar_detection_probability",
                                     "distance_m", "drag_coefficient"}


@pytest.mark.parametrize("name, value, fragment", [
    ("camera.exposure", 0.01, "unknown parameter 'camera.exposure'"),
    ("camera", 1, "is a section"),
    ("seed.x", 1, "seed has no sub-keys"),
    ("camera.exposure_s", "long", "expected a number"),
    ("camera.exposure_s", -0.01, "expected numbers >= 0"),
    ("latency_s", "slow", "expected a number"),
    ("distance_m", 9.0, "a distance from 1.5 to 7.0 m"),
])
def test_bad_parameters_are_named(name, value, fragment):
    with pytest.raises(ScenarioError, match=None) as error:
        set_parameter(Scenario(), name, value)
    assert fragment in str(error.value) and "\n" not in str(error.value)


def test_plans_are_the_same_throws_for_every_pipeline():
    manifest = {"settings": {"first_seed": 100_000, "throws": 3,
                             "pipelines": ["oracle", "colour+ekf"]},
                "scenario_yaml": YAML, "param": None}
    planned = plan_jobs(manifest)
    assert len(planned) == 12 and len({j.key for j in planned}) == 12
    seeds = {p: [(j.distance_m, j.seed) for j in planned if j.pipeline == p]
             for p in ("oracle", "colour+ekf")}
    assert seeds["oracle"] == seeds["colour+ekf"]
    sweep = {**manifest, "param": "distance_m",
             "settings": {**manifest["settings"], "values": [4.0, 6.0]}}
    assert sorted({j.distance_m for j in plan_jobs(sweep)}) == [4.0, 6.0]
    assert len(plan_jobs(sweep)) == 2 * 2 * 3


def test_a_job_scenario_round_trips_through_yaml():
    job = ThrowJob(YAML, "colour+ekf", 6.70, 5, "camera.exposure_s", 0.02)
    scenario = job.scenario()
    assert scenario.camera.exposure_s == 0.02 and scenario.predictor.name == "ekf"
    assert dump_scenario(load_scenario(yaml_text=YAML)) == YAML


# --- journal ------------------------------------------------------------------------
def test_journal_appends_and_drops_a_cut_off_last_line(tmp_path):
    journal = Journal(tmp_path / "records.jsonl")
    journal.append({"job": "a", "x": 1})
    journal.append({"job": "b", "x": 2})
    with open(journal.path, "a") as stream:
        stream.write('{"job": "c", "x"')  # killed mid-write
    assert [r["job"] for r in journal.load()] == ["a", "b"]
    assert journal.path.read_text().count("\n") == 2  # the fragment is gone
    journal.append({"job": "c", "x": 3})
    assert [r["job"] for r in journal.load()] == ["a", "b", "c"]


def test_journal_refuses_a_foreign_file(tmp_path):
    path = tmp_path / "records.jsonl"
    path.write_text("not json\n")
    with pytest.raises(ValueError, match="line 1 is not a JSON record"):
        Journal(path).load()
    path.write_text(json.dumps({"seed": 1}) + "\n")
    with pytest.raises(ValueError, match="no 'job' key"):
        Journal(path).load()


# --- the engine ---------------------------------------------------------------------
def test_engine_runs_every_job_once_and_resumes(tmp_path):
    journal = Journal(tmp_path / "records.jsonl")
    first = run_jobs(jobs(range(4)), journal, workers=2, progress=False,
                     function=engine_faults.fake_throw)
    assert [r["seed"] for r in first] == [0, 1, 2, 3]
    # Each worker built its "cell" once and reused it for its other throws.
    pids = {r["worker_pid"] for r in first}
    assert 1 <= len(pids) <= 2 and os.getpid() not in pids
    assert Counter(r["worker_pid"] for r in first if r["built_cell"]) == dict.fromkeys(pids, 1)
    again = run_jobs(jobs(range(6)), journal, workers=2, progress=False,
                     function=engine_faults.fake_throw)
    assert [r["seed"] for r in again] == list(range(6))
    assert again[:4] == first  # finished throws are not run again
    keys = [r["job"] for r in journal.load()]
    assert len(keys) == len(set(keys)) == 6


def test_a_throw_whose_worker_dies_twice_gets_an_error_record(tmp_path):
    journal = Journal(tmp_path / "records.jsonl")
    records = run_jobs(jobs(range(6)), journal, workers=2, progress=False,
                       function=engine_faults.dies_on_seed_3)
    assert [r["seed"] for r in records] == list(range(6))
    died = records[3]
    assert died["status"] == "error" and died["outcome"] == "error" and not died["caught"]
    assert "worker died twice" in died["error"] and "exit code 9" in died["error"]
    assert all(r["status"] == "ok" for i, r in enumerate(records) if i != 3)


def test_a_throw_whose_worker_dies_once_is_retried(tmp_path, monkeypatch):
    monkeypatch.setenv("ENGINE_FAULTS_DIR", str(tmp_path))
    records = run_jobs(jobs(range(5)), Journal(tmp_path / "r.jsonl"), workers=1,
                       progress=False, function=engine_faults.dies_once_on_seed_3)
    assert all(r["status"] == "ok" for r in records) and records[3]["seed"] == 3
    assert (tmp_path / "seed3.died").exists()


def test_a_throw_that_raises_is_recorded_and_the_run_goes_on(tmp_path):
    records = run_jobs(jobs(range(4)), Journal(tmp_path / "r.jsonl"), workers=1,
                       progress=False, function=engine_faults.raises_on_seed_2)
    assert records[2]["status"] == "error"
    assert records[2]["error"] == "RuntimeError: diverged"
    assert [r["status"] for r in records].count("ok") == 3


def test_engine_refuses_duplicate_jobs(tmp_path):
    with pytest.raises(ValueError, match="unique keys"):
        run_jobs(jobs([1, 1]), Journal(tmp_path / "r.jsonl"), progress=False)


# Every dataset the shipped networks' cards name (models/*.md, docs/learned-pipeline.md):
# localisation seeds 1, 3, 11 and 13, trajectory seeds 1, 21, 31, 41, 51 and 61.
SHIPPED_DATASETS = {1: 6296, 3: 3000, 11: 4000, 13: 10000, 21: 459, 31: 459, 41: 459,
                    51: 459, 61: 459}


def _first_word(seed: int, index: int) -> int:
    """What sample_seed returned before it kept out of the evaluation seeds."""
    return int(np.random.SeedSequence([seed, index]).generate_state(1)[0])


def test_a_dataset_sample_never_throws_an_evaluation_seed():
    from drake_catch.learning.shards import sample_seed
    from drake_catch.seeds import HELD_OUT_RESERVED, TUNING_BLOCK, is_evaluation_seed

    # Two samples whose first word is a held-out and a tuning seed (found by search):
    # sample_seed takes SeedSequence's next word instead.
    assert _first_word(7, 498323) == 101610 and 101610 in HELD_OUT_RESERVED
    assert _first_word(7, 386738) == 3150 and 3150 in TUNING_BLOCK
    for index in (498323, 386738):
        chosen = sample_seed(7, index)
        assert not is_evaluation_seed(chosen)
        assert chosen == int(np.random.SeedSequence([7, index]).generate_state(2)[1])
    assert is_evaluation_seed(100_000) and is_evaluation_seed(109_999)
    assert not is_evaluation_seed(110_000) and not is_evaluation_seed(10_000)


def test_the_shipped_networks_datasets_are_unchanged_by_that_rule():
    # None of their samples' first words was an evaluation seed, so the rule re-makes
    # the same throws: the cards' provenance holds.
    from drake_catch.learning.shards import sample_seed

    for seed, count in SHIPPED_DATASETS.items():
        assert all(sample_seed(seed, i) == _first_word(seed, i) for i in range(count)), seed


def test_where_a_swept_curve_reaches_the_papers_rate():
    from drake_catch.experiments.report import crossing_values
    points = [(0.0, 0.9), (0.5, 0.6), (1.0, 0.2)]
    assert crossing_values(points, 0.5) == pytest.approx([0.625])
    assert crossing_values(points, 0.9) == [0.0]
    assert crossing_values(points, 0.95) == []
    assert crossing_values([(0, 0.4), (1, 0.6), (2, 0.4)], 0.5) == pytest.approx([0.5, 1.5])
