"""The two readings of the paper's ballistic fit on stored tracks, with and without radar.

    python benchmarks/ballistic_readings.py --data DIR [--data DIR ...] [--lead-s 0.3]
        [--scenario YAML] [--blunder-m 0.2]

DIR is a trajectory dataset (`drake-catch dataset trajectories`), every split of it.
For each reading (prediction/ballistic.py: `time`, `depth`) and each choice of points
(camera and radar, as the paper; camera only; each without its blunders, the points
more than `--blunder-m` from the true flight; and the true flight itself at the
camera's capture times, what drag alone costs) it prints the median and
95th-percentile intercept error on the plane Z = -0.4 m, against the stored true
crossing: from the last prefix that ends at least `--lead-s` before the crossing (what
the arm can still act on) and from the whole track before the crossing. The true flight
is the point-mass drag flight from the stored release state with the drag constant of
`--scenario` (default: the built-in scenario's Piglet).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from drake_catch.learning.shards import load_splits
from drake_catch.learning.trajectory_data import KIND
from drake_catch.networks.track_features import array_to_track
from drake_catch.prediction.ballistic import BALLISTIC_CURVES
from drake_catch.scenario import load_scenario
from drake_catch.world.aerodynamics import nominal_drag_per_m, propagate


def tracks(folders: list[Path]):
    """(points (n, 5), true crossing (X, Y), arrival time, release state) of every track."""
    for folder in folders:
        for split in load_splits(folder, KIND).values():
            for points, n, xy, arrival, release in zip(
                    split["points"], split["length"], split["intercept_xy_m"],
                    split["arrival_time_s"], split["release_state"]):
                yield points[:n], np.asarray(xy, float), float(arrival), release


def true_positions(points: np.ndarray, release: np.ndarray, drag_per_m: float) -> np.ndarray:
    """(n, 3) the true flight's position at each point's time."""
    return np.array([propagate(release[:3], release[3:], drag_per_m, float(t))[0]
                     for t in points[:, 0]]).reshape(-1, 3)


def point_choices(points: np.ndarray, truth: np.ndarray, blunder_m: float
                  ) -> dict[str, np.ndarray]:
    """The points each row of the table fits, by name."""
    camera = points[:, 4] > 0.5
    close = np.linalg.norm(points[:, 1:4] - truth, axis=1) <= blunder_m
    exact = points[camera].copy()
    exact[:, 1:4] = truth[camera]
    return {"camera+radar": points, "camera": points[camera],
            f"camera+radar within {blunder_m:g} m": points[close],
            f"camera within {blunder_m:g} m": points[camera & close],
            "true flight at the camera's times": exact}


def intercept_error_m(estimator, points: np.ndarray, xy: np.ndarray) -> float:
    answer = estimator(array_to_track(points)) if len(points) >= 4 else None
    return float(np.linalg.norm(np.array(answer[0]) - xy)) if answer is not None else np.nan


def errors(folders: list[Path], lead_s: float, drag_per_m: float, blunder_m: float
           ) -> dict[tuple[str, str, str], np.ndarray]:
    """Errors [m] keyed by (reading, points, prefix); NaN where the fit gave no answer."""
    found: dict[tuple[str, str, str], list[float]] = {}
    for points, xy, arrival, release in tracks(folders):
        truth = true_positions(points, release, drag_per_m)
        for sensors, chosen in point_choices(points, truth, blunder_m).items():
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
    parser.add_argument("--scenario", type=Path, default=None)
    parser.add_argument("--blunder-m", type=float, default=0.2)
    args = parser.parse_args()
    drag = nominal_drag_per_m(load_scenario(args.scenario))
    table = errors(args.data, args.lead_s, drag, args.blunder_m)
    print_table(table, "points", "tracks")


def print_table(table: dict[tuple, np.ndarray], second: str, counted: str) -> None:
    """Markdown rows keyed (reading, `second`, prefix): answered, median, p95, within 7.5 cm."""
    print(f"| reading | {second} | prefix | {counted} answered | median [cm] | p95 [cm] "
          "| within 7.5 cm |")
    print("|---|---|---|---|---|---|---|")
    for (reading, key, prefix), e in sorted(table.items()):
        ok = e[np.isfinite(e)]
        if not len(ok):
            continue
        shown = f"{key:g}" if isinstance(key, float) else key
        print(f"| {reading} | {shown} | {prefix} | {len(ok)}/{len(e)} "
              f"| {100 * np.median(ok):.1f} | {100 * np.percentile(ok, 95):.1f} "
              f"| {np.mean(e < 0.075):.0%} |")

if __name__ == "__main__":
    main()
