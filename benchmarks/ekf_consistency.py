"""Is the EKF's covariance honest? Its NEES against the true flight, by time before the crossing.

    python benchmarks/ekf_consistency.py [--scenario FILE] [--pipeline colour+ekf]
        [--throws 40] [--seed 100000] [--json OUT]

Simulates throws in the full cell (the arm driven by the named pipeline), logs the
thrown object's true position and velocity at every step, and runs the scenario's own
EKF (its config, the cell's nominal drag) over the throw's final track, the same
detections the live filter saw in capture-time order. After every filtered detection it
compares:

- the state (position and velocity) with the true one at that capture time: the
  normalised estimation error squared, e^T P^-1 e, whose mean is 6 for an honest filter;
- the predicted crossing of the plane with the true one (the drag flight from the true
  release, as the trajectory datasets label it), through the crossing's covariance
  J P J^T: mean 2 when honest, and 95 % of the errors inside its 95 % ellipse;
- the crossing's error with the sigma the filter publishes (worst axis).

Rows are bins of the time before the crossing. A mean NEES far above its dimension is a
filter that believes itself too much, far below one that believes itself too little; the
publish policy's sigma thresholds can only mean what they say if it is near. Throws use
seeds SEED, SEED+1, ... from distance seed mod 2 (the CLI's rule). Asserts nothing.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from drake_catch.cell import build_cell
from drake_catch.experiments.pipelines import apply_pipeline
from drake_catch.frames import INTERCEPTION_PLANE_Z_M
from drake_catch.learning.watched_flight import true_flight_observer
from drake_catch.prediction.ekf import DragEkf, FilterHistory
from drake_catch.scenario import Scenario, load_scenario
from drake_catch.seeds import block_name, distance_for_seed
from drake_catch.world.aerodynamics import propagate_to_plane

# Bins of the time before the true crossing [s]: (from, to].
LEAD_BINS_S = ((0.6, 0.5), (0.5, 0.4), (0.4, 0.3), (0.3, 0.2), (0.2, 0.1), (0.1, 0.0))
# chi-square quantiles at 95 %: 2 degrees of freedom (the crossing), 6 (the state).
CHI2_95 = {2: 5.991, 6: 12.592}


def watched_flight(cell, throw) -> tuple[np.ndarray, object]:
    """Simulates the throw; returns its true flight (t, p, v per step, paper frame) and the
    final track."""
    path = []
    cell.simulate(throw, observer=true_flight_observer(cell, path))
    return np.array(path), cell.final_track(cell.simulator().get_context())


def throw_samples(cell, ekf: DragEkf, seed: int, min_points: int) -> list[dict]:
    """Per filtered detection of one throw: lead time, state and crossing errors, NEES."""
    distance = distance_for_seed(seed, cell.scenario.throw.distances_m)
    throw = cell.sample_throw(distance, seed)
    path, track = watched_flight(cell, throw)
    truth = propagate_to_plane(throw.position_m, throw.velocity_m_s, cell.drag_constant_per_m,
                               INTERCEPTION_PLANE_Z_M)
    arrival_s, crossing_xy = float(truth.time_to_cross_s), truth.position_m[:2]
    history = ekf.follow(track, FilterHistory(), min_points)
    samples = []
    for state in history.states:
        result = state.result()
        if result is None or not 0.0 <= arrival_s - result.time_s <= LEAD_BINS_S[0][0]:
            continue
        prediction = ekf.prediction(result)
        if prediction is None:
            continue
        true_state = [np.interp(result.time_s, path[:, 0], path[:, i]) for i in range(1, 7)]
        error6 = result.x[:6] - np.array(true_state)
        covariance2 = ekf.intercept_covariance(result)
        error2 = np.subtract(prediction.point_m, crossing_xy)
        if not np.all(np.isfinite(covariance2)):
            continue
        samples.append({
            "seed": seed, "lead_s": arrival_s - result.time_s,
            "state_nees": float(error6 @ np.linalg.solve(result.P[:6, :6], error6)),
            "position_nees": float(error6[:3] @ np.linalg.solve(result.P[:3, :3], error6[:3])),
            "position_error_m": error6[:3].tolist(),
            "crossing_nees": float(error2 @ np.linalg.solve(covariance2, error2)),
            "crossing_error_m": float(np.linalg.norm(error2)),
            "published_std_m": float(prediction.std_m)})
    return samples


def table(samples: list[dict]) -> list[dict]:
    """Per lead bin: counts, mean NEES, the share inside the 95 % ellipse, medians."""
    rows = []
    for high, low in LEAD_BINS_S:
        mine = [s for s in samples if low < s["lead_s"] <= high]
        if not mine:
            continue
        crossing = np.array([s["crossing_nees"] for s in mine])
        rows.append({
            "lead_s": [high, low], "estimates": len(mine),
            "throws": len({s["seed"] for s in mine}),
            "state_nees_mean": float(np.mean([s["state_nees"] for s in mine])),
            "state_nees_median": float(np.median([s["state_nees"] for s in mine])),
            "crossing_nees_mean": float(np.mean(crossing)),
            "crossing_inside_95": float(np.mean(crossing <= CHI2_95[2])),
            "crossing_error_median_m": float(np.median([s["crossing_error_m"] for s in mine])),
            "published_std_median_m": float(np.median([s["published_std_m"] for s in mine]))})
    return rows


def markdown(rows: list[dict]) -> str:
    lines = ["| before the crossing [s] | estimates (throws) | state NEES mean / median "
             "(honest: 6 / 5.3) | crossing NEES mean (honest: 2) | inside the 95 % ellipse | "
             "crossing error p50 [cm] | published sigma p50 [cm] |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        high, low = r["lead_s"]
        lines.append(
            f"| {high:.1f}-{low:.1f} | {r['estimates']} ({r['throws']}) | "
            f"{r['state_nees_mean']:.1f} / {r['state_nees_median']:.1f} | "
            f"{r['crossing_nees_mean']:.1f} | {100 * r['crossing_inside_95']:.0f} % | "
            f"{100 * r['crossing_error_median_m']:.1f} | "
            f"{100 * r['published_std_median_m']:.1f} |")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", type=Path, help="scenario YAML (defaults built in)")
    parser.add_argument("--pipeline", default="colour+ekf",
                        help="the pipeline that drives the arm and whose localiser the EKF "
                             "reads (default colour+ekf)")
    parser.add_argument("--throws", type=int, default=40)
    parser.add_argument("--seed", type=int, default=100_000,
                        help="first throw's seed (default 100000, the held-out block)")
    parser.add_argument("--json", type=Path, help="also write the rows and samples here")
    args = parser.parse_args()
    scenario = Scenario() if args.scenario is None else load_scenario(args.scenario)
    scenario = apply_pipeline(scenario, args.pipeline)
    cell = build_cell(scenario)
    ekf = DragEkf(scenario.predictor.ekf, cell.drag_constant_per_m)
    samples = []
    for seed in range(args.seed, args.seed + args.throws):
        samples += throw_samples(cell, ekf, seed, scenario.predictor.min_points)
    rows = table(samples)
    print(f"{args.scenario or 'default scenario'}, {args.pipeline}; {args.throws} throws, "
          f"seeds {args.seed}-{args.seed + args.throws - 1} ({block_name(args.seed)} block)")
    print(markdown(rows))
    if args.json:
        args.json.write_text(json.dumps({"rows": rows, "samples": samples}, indent=1) + "\n")


if __name__ == "__main__":
    main()
