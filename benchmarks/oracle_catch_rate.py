"""Catch rate and flight times of many seeded throws with the oracle predictor.

    python benchmarks/oracle_catch_rate.py [--throws N] [--workers W] [--scenario FILE]

The physical limit of the cell: what a perfect, instant predictor catches. Prints the
catch rate, the outcomes of the misses, and the time-of-flight quantiles per distance
next to the paper's Table I.
"""

import argparse
import collections
import multiprocessing
import statistics

import numpy as np

from drake_catch.cell import build_cell
from drake_catch.scenario import Scenario, load_scenario

PAPER = {5.12: (0.815, 0.974, 1.062), 6.70: (1.135, 1.206, 1.292)}
_cell = None


def _run(job):
    global _cell
    scenario_path, seed = job
    if _cell is None:
        _cell = build_cell(load_scenario(scenario_path) if scenario_path else Scenario())
    distances = _cell.scenario.throw.distances_m
    distance = distances[seed % len(distances)]
    outcome = _cell.simulate(_cell.sample_throw(distance, seed)).outcome
    return distance, seed, outcome


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--throws", type=int, default=100)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--scenario")
    args = parser.parse_args()
    jobs = [(args.scenario, seed) for seed in range(args.throws)]
    with multiprocessing.Pool(args.workers) as pool:
        results = pool.map(_run, jobs, chunksize=1)
    caught = sum(o.caught for _, _, o in results)
    print(f"oracle catch rate: {caught}/{len(results)} ({100 * caught / len(results):.1f} %)")
    misses = collections.Counter(o.outcome for _, _, o in results if not o.caught)
    print(f"misses by outcome: {dict(misses)}; seeds {[s for _, s, o in results if not o.caught]}")
    for distance in sorted({d for d, _, _ in results}):
        tof = [o.time_of_flight_s for d, _, o in results if d == distance and o.time_of_flight_s]
        miss = [o.miss_distance_m for d, _, o in results if d == distance]
        paper = PAPER.get(distance)
        paper_text = (f"paper min/median/max {paper[0]:.3f}/{paper[1]:.3f}/{paper[2]:.3f} s"
                      if paper else "no paper data")
        print(f"{distance:.2f} m: time of flight min/median/max {min(tof):.3f}/"
              f"{statistics.median(tof):.3f}/{max(tof):.3f} s ({paper_text}); "
              f"miss distance median {1000 * statistics.median(miss):.1f} mm, "
              f"95th percentile {1000 * float(np.percentile(miss, 95)):.1f} mm")
    peaks = [max(o.peak_joint_speed_ratio_in_flight) for _, _, o in results]
    print(f"peak joint speed in flight, share of limit: median {statistics.median(peaks):.2f}, "
          f"max {max(peaks):.2f}")


if __name__ == "__main__":
    main()
