"""Where the wall time of one throw goes, per pipeline: a profile grouped by system.

    python benchmarks/profile_throw.py [--pipelines P ...] [--seed S] [--top N]

Per pipeline, in this process: build the cell, one warm-up throw, then one throw (seed S,
the tuning block, the CLI's distance rule) under cProfile. Each function's own time goes
to the drake_catch module it belongs to; a library's (numpy, OpenCV, torch, Drake's Python
bindings) goes to the drake_catch module that called it, split by the callers' shares. What
remains in `Simulator.AdvanceTo` itself is Drake's C++: the plant's step, SceneGraph's
queries, the VTK renders and every C++ system. Prints a table per pipeline and the real-
time factor of the profiled throw (profiling slows the Python part), and the own time of
Drake's heaviest C++ calls per simulated millisecond (the profiler only adds a constant
per call to those, so they are the floor a faster Python could not go below). Asserts
nothing.
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
import time
from collections import defaultdict
from pathlib import Path

from drake_catch.cell import build_cell
from drake_catch.experiments.pipelines import apply_pipeline
from drake_catch.scenario import Scenario
from drake_catch.seeds import distance_for_seed

PACKAGE = str(Path(__import__("drake_catch").__file__).resolve().parent)
SIMULATOR = "AdvanceTo"


def _owner(function: tuple) -> str | None:
    """The drake_catch module of a profiled function, or None for anything else."""
    filename = function[0]
    if filename.startswith(PACKAGE):
        return filename[len(PACKAGE) + 1:].removesuffix(".py").replace("/", ".")
    if SIMULATOR in function[2]:
        return "Drake C++ (plant step, SceneGraph, renders, C++ systems)"
    return None


def grouped_seconds(stats: pstats.Stats) -> dict[str, float]:
    """Own time per drake_catch module, libraries' time charged to their callers."""
    raw = stats.stats  # function -> (cc, nc, tt, ct, callers)
    groups: dict[str, float] = defaultdict(float)
    memo: dict[tuple, dict[str, float]] = {}

    def shares(function: tuple, depth: int = 0) -> dict[str, float]:
        """How one second of this function's own time splits among the owners above."""
        owner = _owner(function)
        if owner is not None:
            return {owner: 1.0}
        if function in memo:
            return memo[function]
        callers = raw[function][4]
        total = sum(entry[3] for entry in callers.values()) if callers else 0.0
        if depth > 40 or total <= 0.0:
            return {"other (start-up, the profiler)": 1.0}
        memo[function] = {}  # a recursion's cycle charges the rest to the first caller
        split: dict[str, float] = defaultdict(float)
        for caller, entry in callers.items():
            for name, share in shares(caller, depth + 1).items():
                split[name] += share * entry[3] / total
        memo[function] = dict(split)
        return memo[function]

    for function, (_, _, own, _, _) in raw.items():
        for name, share in shares(function).items():
            groups[name] += own * share
    return dict(groups)


def drake_calls(stats: pstats.Stats) -> list[tuple[str, int, float]]:
    """Drake's built-in (C++) functions: (name, calls, own seconds), heaviest first.

    A port's `Eval` holds the C++ work it triggers: the first Eval of the plant's contact
    results in a step runs the step's geometry query and contact solve.
    """
    calls = []
    for (filename, _, name), (_, count, own, _, _) in stats.stats.items():
        if filename == "~" and "pydrake." in name:
            calls.append((name.removeprefix("<built-in method ").removesuffix(">"), count, own))
    return sorted(calls, key=lambda call: -call[2])


def profile_pipeline(pipeline: str, seed: int) -> tuple[pstats.Stats, float, float]:
    scenario = apply_pipeline(Scenario(), pipeline)
    cell = build_cell(scenario)
    distances = scenario.throw.distances_m
    cell.simulate(cell.sample_throw(distance_for_seed(seed + 1, distances), seed + 1))
    throw = cell.sample_throw(distance_for_seed(seed, distances), seed)
    profiler = cProfile.Profile()
    start = time.perf_counter()
    profiler.enable()
    result = cell.simulate(throw)
    profiler.disable()
    wall = time.perf_counter() - start
    return pstats.Stats(profiler), wall, result.outcome.decided_time_s


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pipelines", nargs="+", default=["oracle", "colour+ekf",
                                                           "colour+cnn", "cnn+cnn"])
    parser.add_argument("--seed", type=int, default=1000)
    parser.add_argument("--top", type=int, default=12)
    parser.add_argument("--top-drake", type=int, default=4,
                        help="Drake C++ calls to list per pipeline")
    args = parser.parse_args()
    for pipeline in args.pipelines:
        stats, wall, simulated = profile_pipeline(pipeline, args.seed)
        groups = grouped_seconds(stats)
        total = sum(groups.values())
        print(f"\n## {pipeline}: seed {args.seed}, {simulated:.2f} s simulated in {wall:.2f} s "
              f"under the profiler (real-time factor {simulated / wall:.2f})\n")
        print("| part | s | share |\n|---|---|---|")
        ranked = sorted(groups.items(), key=lambda item: -item[1])
        for name, seconds in ranked[:args.top]:
            print(f"| {name} | {seconds:.2f} | {100 * seconds / total:.0f} % |")
        rest = sum(seconds for _, seconds in ranked[args.top:])
        print(f"| the other {len(ranked) - args.top} modules | {rest:.2f} | "
              f"{100 * rest / total:.0f} % |")
        milliseconds = 1000.0 * simulated
        print("\n| Drake C++ call (own time) | calls | us per call | us per simulated ms |\n"
              "|---|---|---|---|")
        heaviest = drake_calls(stats)[:args.top_drake]
        for name, count, own in heaviest:
            print(f"| `{name}` | {count} | {1e6 * own / count:.0f} | "
                  f"{1e6 * own / milliseconds:.0f} |")
        floor = sum(own for _, _, own in heaviest) / simulated
        print(f"\nThose {len(heaviest)} calls alone: {floor:.2f} s of wall time per simulated "
              f"second, a real-time factor of at most {1.0 / floor:.2f} with no Python at all.")


if __name__ == "__main__":
    main()
