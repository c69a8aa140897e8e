"""How an experiment scales on Ray: 1 and 2 workers measured here, 1,000 estimated.

    python benchmarks/ray_scaling.py [--throws 8] [--pipeline colour+ekf]

Starts a local Ray head with 2 CPUs (a stand-in for a cluster: the same actors, object
store and driver loop as on many machines) and runs the same throws through
`run_jobs(..., ray_address="auto")` on 1 and then 2 workers, each after one warm-up run
that pays Ray's start-up. Prints the wall time of each and the speed-up.

Then it measures what the driver does per throw, the part that does not shrink with
more workers: appending a record to the journal, the size of a job (the scenario YAML is
shipped with every job) and of a record, and `ray.wait` over as many in-flight results
as there would be workers. From those it prints how many throws per second one driver
could take, against what 1,000 workers would produce. Asserts nothing.
"""

from __future__ import annotations

import argparse
import json
import os
import pickle
import tempfile
import time
from pathlib import Path

from drake_catch.experiments.engine import run_jobs
from drake_catch.experiments.jobs import ThrowJob
from drake_catch.experiments.journal import Journal
from drake_catch.scenario import Scenario, dump_scenario
from drake_catch.seeds import distance_for_seed

DISTANCES_M = [5.12, 6.70]


def _jobs(pipeline: str, first_seed: int, throws: int) -> list[ThrowJob]:
    text = dump_scenario(Scenario())
    return [ThrowJob(text, pipeline, distance_for_seed(seed, DISTANCES_M), seed)
            for seed in range(first_seed, first_seed + throws)]


def timed_run(jobs: list[ThrowJob], workers: int) -> tuple[float, list[dict]]:
    """Wall time of one run_jobs on Ray with `workers` actors (a fresh journal)."""
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        records = run_jobs(jobs, Journal(Path(folder) / "records.jsonl"), workers=workers,
                           ray_address="auto", progress=False)
        return time.perf_counter() - start, records


def driver_costs(record: dict, job: ThrowJob, in_flight: int) -> dict:
    """The driver's own work per throw, measured: journal append, wait, payload sizes."""
    import ray

    with tempfile.TemporaryDirectory() as folder:
        journal = Journal(Path(folder) / "records.jsonl")
        start = time.perf_counter()
        for index in range(2000):
            journal.append({**record, "job": f"{record['job']}#{index}"})
        append_s = (time.perf_counter() - start) / 2000
    refs = [ray.put(index) for index in range(in_flight)]
    start = time.perf_counter()
    for _ in range(200):
        ray.wait(refs, num_returns=1)
    wait_s = (time.perf_counter() - start) / 200
    return {"append_s": append_s, "wait_s": wait_s,
            "job_bytes": len(pickle.dumps(job)),
            "record_bytes": len(json.dumps(record).encode())}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--throws", type=int, default=8)
    parser.add_argument("--pipeline", default="colour+ekf")
    parser.add_argument("--workers-at-scale", type=int, default=1000)
    args = parser.parse_args()

    import ray

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, logging_level="ERROR")
    try:
        # One throw per worker count first: Ray's own start-up (the first actors, the
        # first import of drake_catch in them) is paid once per cluster, not per run.
        timed_run(_jobs(args.pipeline, 1900, 2), 2)
        jobs = _jobs(args.pipeline, 1000, args.throws)
        times, records = {}, {}
        for workers in (1, 2):
            times[workers], records[workers] = timed_run(jobs, workers)
            print(f"ray, {args.pipeline}, {args.throws} throws, {workers} worker(s): "
                  f"{times[workers]:.1f} s (actor start-up and diagram builds included)",
                  flush=True)
        assert records[1] == records[2], "the same throws gave other records"
        speedup = times[1] / times[2]
        print(f"speed-up from 1 to 2 workers: {speedup:.2f}x ({100 * speedup / 2:.0f} % of "
              f"linear) on {os.cpu_count()} cores")

        per_throw_s = times[2] * 2 / args.throws  # one worker's time per throw
        costs = driver_costs(records[2][0], jobs[0], args.workers_at_scale)
        driver_s = costs["append_s"] + costs["wait_s"]
        produced = args.workers_at_scale / per_throw_s
        print(f"\nper throw on the driver: journal append {1e6 * costs['append_s']:.0f} us, "
              f"ray.wait over {args.workers_at_scale} in-flight results "
              f"{1e6 * costs['wait_s']:.0f} us; job {costs['job_bytes']} bytes (the scenario "
              f"YAML travels with each), record {costs['record_bytes']} bytes")
        print(f"{args.workers_at_scale} workers at {per_throw_s:.1f} s per throw produce "
              f"{produced:.0f} throws/s; one driver takes {1 / driver_s:.0f} throws/s "
              f"({100 * produced * driver_s:.0f} % of its time); the job stream is "
              f"{produced * costs['job_bytes'] / 1e6:.2f} MB/s out, the records "
              f"{produced * costs['record_bytes'] / 1e6:.2f} MB/s in")
    finally:
        ray.shutdown()


if __name__ == "__main__":
    main()
