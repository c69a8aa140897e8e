"""The two readings of the paper's ballistic fit on stored tracks, with and without radar.

    python benchmarks/ballistic_readings.py --data DIR [--data DIR ...] [--lead-s 0.3]

DIR is a trajectory dataset (`drake-catch dataset trajectories`), every split of it.
For each reading (prediction/ballistic.py: `time`, `depth`) and each choice of points
(camera and radar, as the paper; camera only) it prints the median and 95th-percentile
intercept error on the plane Z = -0.4 m, against the stored true crossing: from the
last prefix that ends at least `--lead-s` before the crossing (what the arm can still
act on) and from the whole track before the crossing.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from drake_catch.learning.shards import load_splits
from drake_catch.learning.trajectory_data import KIND
from drake_catch.networks.track_features import array_to_track
from drake_catch.prediction.ballistic import BALLISTIC_CURVES


def tracks(folders: list[Path]):
    """(points (n, 5), true crossing (X, Y), arrival time) of every stored track."""
    for folder in folders:
        for split in load_splits(folder, KIND).values():
            for points, n, xy, arrival in zip(split["points"], split["length"],
                                              split["intercept_xy_m"],
                                              split["arrival_time_s"]):
                yield points[:n], np.asarray(xy, float), float(arrival)


def intercept_error_m(estimator, points: np.ndarray, xy: np.ndarray) -> float:
    answer = estimator(array_to_track(points)) if len(points) >= 4 else None
    return float(np.linalg.norm(np.array(answer[0]) - xy)) if answer is not None else np.nan


def errors(folders: list[Path], lead_s: float) -> dict[tuple[str, str, str], np.ndarray]:
    """Errors [m] keyed by (reading, points, prefix); NaN where the fit gave no answer."""
    found: dict[tuple[str, str, str], list[float]] = {}
    for points, xy, arrival in tracks(folders):
        for sensors, keep in (("camera+radar", np.ones(len(points), bool)),
                              ("camera", points[:, 4] > 0.5)):
            chosen = points[keep]
            prefixes = {"whole": chosen[chosen[:, 0] < arrival],
                        f"{lead_s:g} s ahead": chosen[chosen[:, 0] <= arrival - lead_s]}
            for reading, estimator in BALLISTIC_CURVES.items():
                for prefix, selected in prefixes.items():
                    found.setdefault((reading, sensors, prefix), []).append(
                        intercept_error_m(estimator, selected, xy))
    return {key: np.array(values) for key, values in found.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, action="append", required=True)
    parser.add_argument("--lead-s", type=float, default=0.3)
    args = parser.parse_args()
    table = errors(args.data, args.lead_s)
    print("| reading | points | prefix | tracks answered | median [cm] | p95 [cm] "
          "| within 7.5 cm |")
    print("|---|---|---|---|---|---|---|")
    for (reading, sensors, prefix), e in sorted(table.items()):
        ok = e[np.isfinite(e)]
        if not len(ok):
            continue
        print(f"| {reading} | {sensors} | {prefix} | {len(ok)}/{len(e)} "
              f"| {100 * np.median(ok):.1f} | {100 * np.percentile(ok, 95):.1f} "
              f"| {np.mean(e < 0.075):.0%} |")


if __name__ == "__main__":
    main()
