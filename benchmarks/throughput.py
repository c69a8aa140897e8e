"""Throws per core-hour for each pipeline, now and at an earlier commit, and the speed-up
from 1 to 2 workers of the batch engine.

    python benchmarks/throughput.py [--throws N] [--pipelines P ...] [--baseline-rev REV]
                                    [--workers-throws N]

Each pipeline runs in a fresh process on one core: build the cell, one warm-up throw,
then N timed throws (seeds 1000 + i, tuning block, the CLI's distance rule). With
--baseline-rev the same measurement runs on a `git worktree` of that commit, one after
the other in this run, so the two numbers share the machine. Asserts nothing.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PIPELINES = {"oracle": ("none", "oracle"), "colour+ekf": ("colour", "ekf"),
             "colour+ballistic": ("colour", "ballistic"), "colour+cnn": ("colour", "cnn"),
             "cnn+ballistic": ("cnn", "ballistic"), "cnn+cnn": ("cnn", "cnn")}


def measure(pipeline: str, throws: int) -> dict:
    """Runs in the child: only the API every version has (build_cell, simulate)."""
    from drake_catch.cell import build_cell
    from drake_catch.scenario import Scenario
    scenario = Scenario()
    scenario.perception.localizer, scenario.predictor.name = PIPELINES[pipeline]
    start = time.perf_counter()
    cell = build_cell(scenario)
    build_s = time.perf_counter() - start
    distances = scenario.throw.distances_m
    cell.simulate(cell.sample_throw(distances[1], 999))  # warm-up
    walls, simulated, caught = [], [], 0
    for seed in range(1000, 1000 + throws):
        throw = cell.sample_throw(distances[seed % 2], seed)
        start = time.perf_counter()
        result = cell.simulate(throw)
        walls.append(time.perf_counter() - start)
        simulated.append(result.outcome.decided_time_s or scenario.judge.timeout_s)
        caught += result.outcome.caught
    return {"build_s": build_s, "wall_s": walls, "simulated_s": simulated, "caught": caught}


def run_child(source: Path, pipeline: str, throws: int) -> dict:
    env = {**os.environ, "PYTHONPATH": str(source), "OMP_NUM_THREADS": "1"}
    output = subprocess.run(
        [sys.executable, str(Path(__file__).resolve()), "--child", pipeline, str(throws)],
        cwd=source, env=env, capture_output=True, text=True, check=True).stdout
    return json.loads(output.strip().splitlines()[-1])


def report(label: str, pipeline: str, row: dict) -> float:
    mean = sum(row["wall_s"]) / len(row["wall_s"])
    rtf = sum(row["simulated_s"]) / sum(row["wall_s"])
    print(f"{label:9s} {pipeline:17s} {mean:6.2f} s per throw  {3600 / mean:6.0f} throws per "
          f"core-hour  real-time factor {rtf:.2f}  (caught {row['caught']}/{len(row['wall_s'])})",
          flush=True)
    return mean


def workers_speedup(throws: int) -> None:
    from drake_catch.experiments.engine import run_jobs
    from drake_catch.experiments.jobs import ThrowJob
    from drake_catch.experiments.journal import Journal
    from drake_catch.scenario import Scenario, dump_scenario
    text = dump_scenario(Scenario())
    jobs = [ThrowJob(text, "colour+ekf", (5.12, 6.70)[seed % 2], seed)
            for seed in range(1000, 1000 + throws)]
    times = {}
    for workers in (1, 2):
        with tempfile.TemporaryDirectory() as folder:
            start = time.perf_counter()
            run_jobs(jobs, Journal(Path(folder) / "records.jsonl"), workers=workers,
                     progress=False)
            times[workers] = time.perf_counter() - start
        print(f"engine, colour+ekf, {throws} throws, {workers} worker(s): "
              f"{times[workers]:.1f} s (worker start-up and diagram builds included)", flush=True)
    print(f"speed-up from 1 to 2 workers: {times[1] / times[2]:.2f}x on {os.cpu_count()} cores")


def main() -> None:
    if len(sys.argv) == 4 and sys.argv[1] == "--child":
        print(json.dumps(measure(sys.argv[2], int(sys.argv[3]))))
        return
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--throws", type=int, default=4)
    parser.add_argument("--pipelines", nargs="+", default=list(PIPELINES), choices=PIPELINES)
    parser.add_argument("--baseline-rev", help="an earlier commit to compare with")
    parser.add_argument("--workers-throws", type=int, default=8,
                        help="throws for the 1-vs-2-worker comparison (0: skip)")
    args = parser.parse_args()
    baseline = None
    if args.baseline_rev:
        baseline = Path(tempfile.mkdtemp(prefix="drake_catch_baseline_"))
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(baseline),
                        args.baseline_rev], check=True, capture_output=True)
    try:
        for pipeline in args.pipelines:
            now = report("now", pipeline, run_child(ROOT, pipeline, args.throws))
            if baseline is not None:
                try:
                    before = report(args.baseline_rev[:9], pipeline,
                                    run_child(baseline, pipeline, args.throws))
                    print(f"{'':9s} {pipeline:17s} speed-up {before / now:.2f}x", flush=True)
                except subprocess.CalledProcessError as error:
                    print(f"{args.baseline_rev[:9]} {pipeline}: failed "
                          f"({error.stderr.strip().splitlines()[-1]})")
        if args.workers_throws:
            workers_speedup(args.workers_throws)
    finally:
        if baseline is not None:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force",
                            str(baseline)], check=False, capture_output=True)


if __name__ == "__main__":
    main()
