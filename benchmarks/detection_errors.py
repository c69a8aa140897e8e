"""Each sensor's detections on stored tracks against the true flight, per dataset.

    python benchmarks/detection_errors.py --data DIR [--data DIR ...] [--scenario YAML]

DIR is a trajectory dataset (`drake-catch dataset trajectories`). The true position at
each capture time is the point-mass drag flight from the stored release state, with the
drag constant of `--scenario` (default: the built-in scenario's Piglet). Per dataset and
sensor it prints the median error on each paper-frame axis (a bias), its robust spread
(1.4826 MAD), the 95th percentile of the 3D error and the share of detections more than
20 cm off.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from drake_catch.learning.shards import load_splits
from drake_catch.learning.trajectory_data import KIND
from drake_catch.scenario import load_scenario
from drake_catch.world.aerodynamics import nominal_drag_per_m, propagate


def detection_errors(folder: Path, drag_per_m: float) -> dict[str, np.ndarray]:
    """(N, 3) detection minus truth [m] per sensor ("camera", "radar")."""
    found: dict[str, list[np.ndarray]] = {"camera": [], "radar": []}
    for split in load_splits(folder, KIND).values():
        for points, n, release in zip(split["points"], split["length"], split["release_state"]):
            for t, x, y, z, flag in points[:n]:
                truth, _ = propagate(release[:3], release[3:], drag_per_m, float(t))
                found["camera" if flag > 0.5 else "radar"].append(np.array([x, y, z]) - truth)
    return {sensor: np.array(errors).reshape(-1, 3) for sensor, errors in found.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, action="append", required=True)
    parser.add_argument("--scenario", type=Path, default=None)
    args = parser.parse_args()
    drag = nominal_drag_per_m(load_scenario(args.scenario))
    print("| dataset | sensor | detections | median X / Y / Z [cm] | spread X / Y / Z [cm] "
          "| p95 3D [cm] | over 20 cm |")
    print("|---|---|---|---|---|---|---|")
    for folder in args.data:
        for sensor, e in detection_errors(folder, drag).items():
            if not len(e):
                continue
            median = np.median(e, axis=0)
            spread = 1.4826 * np.median(np.abs(e - median), axis=0)
            norm = np.linalg.norm(e, axis=1)
            print(f"| {folder.name} | {sensor} | {len(e)} | "
                  f"{' / '.join(f'{100 * v:.1f}' for v in median)} | "
                  f"{' / '.join(f'{100 * v:.1f}' for v in spread)} | "
                  f"{100 * np.percentile(norm, 95):.1f} | {np.mean(norm > 0.2):.0%} |")


if __name__ == "__main__":
    main()
