"""Compute time of the EKF per new detection: recursive step against refiltering the track.

    python benchmarks/ekf_update_cost.py [--throws N]

Simulates N seeded throws of the default scenario (colour filter + EKF in the loop,
tuning seeds from 1000), then, for each prefix of each final track, times one new
detection two ways: the closed loop's recursive update (`DragEkf.follow` from the
previous prefix's history, then the predicted crossing) and a filter rerun over the
whole prefix (`DragEkf.intercept`), the way drake-catch 0.5.0 and earlier worked.
Prints the median per track length. Asserts nothing; run it on an otherwise idle machine.
"""

import argparse
import time
from collections import defaultdict

import numpy as np

from drake_catch.cell import build_cell
from drake_catch.contracts import Track
from drake_catch.prediction.ekf import DragEkf, FilterHistory
from drake_catch.scenario import Scenario


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--throws", type=int, default=4)
    args = parser.parse_args()
    scenario = Scenario()
    scenario.predictor.name = "ekf"
    cell = build_cell(scenario)
    ekf = DragEkf(scenario.predictor.ekf, cell.drag_constant_per_m)
    recursive, rerun = defaultdict(list), defaultdict(list)
    for seed in range(1000, 1000 + args.throws):
        throw = cell.sample_throw(scenario.throw.distances_m[seed % 2], seed)
        cell.simulate(throw)
        detections = cell.final_track(cell.simulator().get_context()).detections
        history = FilterHistory()
        for n in range(1, len(detections) + 1):
            prefix = Track(detections[:n])
            start = time.perf_counter()
            history = ekf.follow(prefix, history)
            ekf.prediction(history.latest().result())
            middle = time.perf_counter()
            ekf.intercept(prefix)
            end = time.perf_counter()
            bucket = 10 * ((n - 1) // 10) + 10
            recursive[bucket].append(middle - start)
            rerun[bucket].append(end - middle)
    print(f"{args.throws} throws; median time per new detection, prediction included [ms]")
    print("| detections in the track | recursive update | rerun over the track |")
    print("|---|---|---|")
    for bucket in sorted(recursive):
        print(f"| {bucket - 9}-{bucket} | {1e3 * np.median(recursive[bucket]):.2f} "
              f"| {1e3 * np.median(rerun[bucket]):.2f} |")
    every = [t for samples in recursive.values() for t in samples]
    whole = [t for samples in rerun.values() for t in samples]
    print(f"all detections: recursive {1e3 * np.median(every):.2f} ms median, "
          f"{1e3 * np.percentile(every, 95):.2f} ms p95; rerun "
          f"{1e3 * np.median(whole):.2f} ms median, {1e3 * np.percentile(whole, 95):.2f} ms p95")


if __name__ == "__main__":
    main()
