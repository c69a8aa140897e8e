"""What drag alone costs the paper's ballistic fit: perfect detections, drag swept.

    python benchmarks/ballistic_drag_floor.py --data DIR [--data DIR ...]
        [--drag-per-m 0 0.015 0.03 0.045 0.06] [--lead-s 0.3]

DIR is a trajectory dataset (`drake-catch dataset trajectories`). Each stored throw keeps
its release point, its aim (the stored true crossing) and its flight time; for each drag
constant k = rho Cd A / 2m the launch velocity that meets them is solved again
(world/thrower.py does the same), and the fit is given the exact positions of that
flight at the track's camera capture times: no noise, no blunders, no radar. It prints,
per reading of the fit (prediction/ballistic.py: `time`, `depth`) and per k, the median
intercept error on the plane Z = -0.4 m and the share of throws within the basket's
7.5 cm, from the whole track before the crossing and from the last prefix at least
`--lead-s` before it. Our Piglet: k = 0.06 1/m (docs/physics.md). Asserts nothing.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from ballistic_readings import intercept_error_m, print_table  # the sibling script

from drake_catch.frames import INTERCEPTION_PLANE_Z_M
from drake_catch.learning.shards import load_splits
from drake_catch.learning.trajectory_data import KIND
from drake_catch.prediction.ballistic import BALLISTIC_CURVES
from drake_catch.world.aerodynamics import propagate, solve_launch_velocity


def throws(folders: list[Path]):
    """(camera capture times, release position, aim XY, flight time) of every stored throw."""
    for folder in folders:
        for split in load_splits(folder, KIND).values():
            for points, n, xy, arrival, release in zip(
                    split["points"], split["length"], split["intercept_xy_m"],
                    split["arrival_time_s"], split["release_state"]):
                camera = points[:n][points[:n, 4] > 0.5]
                yield camera[:, 0], np.asarray(release[:3], float), np.asarray(xy, float), \
                    float(arrival)


def exact_points(times: np.ndarray, release: np.ndarray, velocity: np.ndarray,
                 k: float) -> np.ndarray:
    """(n, 5) track points (t, X, Y, Z, camera flag) on the drag flight at `times`."""
    rows, t_now, p, v = [], 0.0, release, velocity
    for t in np.sort(times):
        p, v = propagate(p, v, k, float(t) - t_now)
        t_now = float(t)
        rows.append([t, *p, 1.0])
    return np.array(rows).reshape(-1, 5)


def floor(folders: list[Path], drags: list[float], lead_s: float) -> dict[tuple, np.ndarray]:
    """Errors [m] keyed by (reading, k, prefix); NaN where the fit gave no answer."""
    found: dict[tuple, list[float]] = {}
    for times, release, xy, flight_s in throws(folders):
        target = np.array([xy[0], xy[1], INTERCEPTION_PLANE_Z_M])
        for k in drags:
            velocity = solve_launch_velocity(release, target, flight_s, k)
            points = exact_points(times[times < flight_s], release, velocity, k)
            prefixes = {"whole": points, f"{lead_s:g} s ahead":
                        points[points[:, 0] <= flight_s - lead_s]}
            for reading, estimator in BALLISTIC_CURVES.items():
                for prefix, chosen in prefixes.items():
                    found.setdefault((reading, k, prefix), []).append(
                        intercept_error_m(estimator, chosen, xy))
    return {key: np.array(values) for key, values in found.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, action="append", required=True)
    parser.add_argument("--drag-per-m", type=float, nargs="+",
                        default=[0.0, 0.015, 0.03, 0.045, 0.06])
    parser.add_argument("--lead-s", type=float, default=0.3)
    args = parser.parse_args()
    print_table(floor(args.data, args.drag_per_m, args.lead_s), "k [1/m]", "throws")

if __name__ == "__main__":
    main()
