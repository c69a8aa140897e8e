"""Catch rate and flight times of many seeded throws, for one predictor.

    python benchmarks/catch_rate.py [--predictor P] [--localizer L] [--throws N]
                                    [--workers W] [--scenario FILE]

With the oracle, the limit of the cell (with `predictor.latency.preset: fixed` and
`fixed_s: 0`, the physical limit); with ballistic, ekf or cnn, the pipeline from the
sensors, with the colour filter or the CNN localiser on the camera.
Prints the catch rate, the outcomes of the misses, the time-of-flight quantiles per
distance next to the paper's Table I, the miss distances, and the final estimates' error.
"""

import argparse
import collections
import multiprocessing
import statistics

import numpy as np

from drake_catch.cell import build_cell
from drake_catch.registry import PREDICTORS, localizer_choices
from drake_catch.scenario import Scenario, load_scenario

PAPER = {5.12: (0.815, 0.974, 1.062), 6.70: (1.135, 1.206, 1.292)}
_cell = None


def _run(job):
    global _cell
    scenario_path, predictor, localizer, seed = job
    if _cell is None:
        scenario = load_scenario(scenario_path) if scenario_path else Scenario()
        scenario.predictor.name = predictor or scenario.predictor.name
        scenario.perception.localizer = localizer or scenario.perception.localizer
        _cell = build_cell(scenario)
    distances = _cell.scenario.throw.distances_m
    distance = distances[seed % len(distances)]
    result = _cell.simulate(_cell.sample_throw(distance, seed))
    return distance, seed, result.outcome, result.perception.final_intercept_error_m


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--throws", type=int, default=100)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--scenario")
    parser.add_argument("--predictor", choices=PREDICTORS.names())
    parser.add_argument("--localizer", choices=localizer_choices())
    args = parser.parse_args()
    jobs = [(args.scenario, args.predictor, args.localizer, seed)
            for seed in range(args.throws)]
    with multiprocessing.Pool(args.workers) as pool:
        full = pool.map(_run, jobs, chunksize=1)
    results = [row[:3] for row in full]
    errors = [row[3] for row in full if row[3] is not None]
    caught = sum(o.caught for _, _, o in results)
    name = args.predictor or "scenario's predictor"
    print(f"{name} catch rate: {caught}/{len(results)} ({100 * caught / len(results):.1f} %)")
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
    if errors:
        print(f"final estimate's error: median {100 * statistics.median(errors):.1f} cm "
              f"over {len(errors)} throws with an estimate")


if __name__ == "__main__":
    main()
