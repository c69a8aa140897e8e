"""The batch engine on Ray: a local Ray instance started here gives the same records."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

from drake_catch.experiments.engine import run_jobs
from drake_catch.experiments.jobs import ThrowJob
from drake_catch.experiments.journal import Journal
from drake_catch.scenario import Scenario, dump_scenario
from drake_catch.seeds import distance_for_seed
from tests.cli_runner import kill_after_records

import engine_faults

pytestmark = [pytest.mark.slow,  # minutes of simulation: CI's slow stage
              pytest.mark.needs("ray")]

try:
    import ray
except ImportError:  # the marker above skips, or under CI fails, every test here
    ray = None
YAML = dump_scenario(Scenario())


@pytest.fixture(scope="module")
def faults_dir(tmp_path_factory):
    """Where engine_faults.dies_once_on_seed_3 leaves its marker, for Ray's workers too."""
    return tmp_path_factory.mktemp("engine_faults")


@pytest.fixture(scope="module")
def local_ray(faults_dir):
    # Ray's workers import the tests' fault-injecting job functions from this folder.
    path = os.pathsep.join([str(Path(__file__).parent), os.environ.get("PYTHONPATH", "")])
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, logging_level="ERROR",
             runtime_env={"env_vars": {"PYTHONPATH": path,
                                       "ENGINE_FAULTS_DIR": str(faults_dir)}})
    yield ray
    ray.shutdown()


def test_the_same_seeds_give_identical_records_locally_and_on_ray(local_ray, tmp_path):
    # One throw per pipeline: the oracle's and the sensors' (their noise is seeded per
    # system, which must not depend on the process that builds the diagram).
    jobs = [ThrowJob(YAML, pipeline, distance_for_seed(seed, [5.12, 6.70]), seed)
            for pipeline, seed in (("oracle", 1000), ("colour+ekf", 1001))]
    local = run_jobs(jobs, Journal(tmp_path / "local.jsonl"), workers=2, progress=False)
    on_ray = run_jobs(jobs, Journal(tmp_path / "ray.jsonl"), ray_address="auto", progress=False)
    assert on_ray == local
    assert all(r["status"] == "ok" for r in local)


def test_a_ray_actor_that_dies_twice_gives_an_error_record(local_ray, tmp_path):
    jobs = [ThrowJob(YAML, "oracle", 5.12, seed) for seed in range(5)]
    records = run_jobs(jobs, Journal(tmp_path / "r.jsonl"), ray_address="auto",
                       progress=False, function=engine_faults.dies_on_seed_3)
    assert [r["status"] for r in records] == ["ok", "ok", "ok", "error", "ok"]
    assert "worker died twice" in records[3]["error"]


def test_a_ray_actor_that_dies_once_is_replaced_and_its_throw_retried(local_ray, faults_dir,
                                                                     tmp_path):
    jobs = [ThrowJob(YAML, "oracle", 5.12, seed) for seed in range(5)]
    records = run_jobs(jobs, Journal(tmp_path / "r.jsonl"), ray_address="auto",
                       progress=False, function=engine_faults.dies_once_on_seed_3)
    assert [r["status"] for r in records] == ["ok"] * 5 and records[3]["seed"] == 3
    assert (faults_dir / "seed3.died").exists()  # it did die, once


def test_the_command_on_ray_resumes_after_a_kill_without_losing_or_repeating(local_ray,
                                                                              tmp_path):
    # The CLI's --ray path at the cluster's HOST:PORT, in its own process, killed once
    # two records are in; the re-run (on the same cluster) finishes the other four.
    address = local_ray.get_runtime_context().gcs_address
    args = [sys.executable, "-m", "drake_catch", "experiment", "catch-rate", "--out",
            str(tmp_path), "--throws-per-distance", "3", "--pipelines", "oracle", "--seed",
            "1000", "--ray", address, "--playbacks", "0", "-q"]
    journal = tmp_path / "records.jsonl"
    kept = kill_after_records(args, journal)
    assert 2 <= kept.count(b"\n") < 6
    result = subprocess.run(args, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    data = journal.read_bytes()
    assert data.startswith(kept[:kept.rindex(b"\n") + 1])
    records = Journal(journal).load()
    keys = [r["job"] for r in records]
    assert len(keys) == len(set(keys)) == 6 and all(r["status"] == "ok" for r in records)
    assert "oracle" in result.stdout and "caught" in result.stdout
