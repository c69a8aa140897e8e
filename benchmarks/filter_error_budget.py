"""Where the EKF's error comes from, for one thrown object: detections, state, flight model.

    python benchmarks/filter_error_budget.py [--object bottle] [--throws 8] [--seed 5]
                                             [--localizer colour]

Simulates throws of a trajectory dataset's sampler (dataset seed S, the arm on the
oracle) and watches the object's centre of mass at every step. Per throw it prints:
- how far the point-mass drag flight from the TRUE state lands from the true crossing,
  0.4 / 0.3 / 0.2 / 0.1 s before it (the flight model's own share of the error);
- the camera's and the radar's detection errors against the centre of mass at their
  capture times (mean and spread per paper axis);
- the EKF over the detections captured up to 0.3 and 0.2 s before the crossing: its
  position and velocity errors and where its crossing lands.
The medians over the throws close the table. Asserts nothing.
"""

from __future__ import annotations

import argparse

import numpy as np

from drake_catch.contracts import Sensor, Track
from drake_catch.frames import INTERCEPTION_PLANE_Z_M
from drake_catch.learning.watched_flight import watched_sampler
from drake_catch.prediction.ekf import DragEkf
from drake_catch.scenario.objects import OBJECTS
from drake_catch.world.aerodynamics import propagate_to_plane

LEADS_S = (0.4, 0.3, 0.2, 0.1)
FILTER_LEADS_S = (0.3, 0.2)


def throw_budget(sampler, path, index: int, ekf: DragEkf, nominal_k: float) -> dict:
    sample = sampler.sample(index)
    truth = np.array(path)
    crossing_t, crossing_xy = float(sample["arrival_time_s"]), sample["intercept_xy_m"]
    track = sampler.cell.final_track(sampler.cell.simulator().get_context())

    def at(t: float) -> np.ndarray:
        return truth[min(np.searchsorted(truth[:, 0], t), len(truth) - 1)]

    model_cm = []
    for lead in LEADS_S:
        state = at(crossing_t - lead)
        flight = propagate_to_plane(state[1:4], state[4:7], nominal_k, INTERCEPTION_PLANE_Z_M)
        model_cm.append(100 * np.linalg.norm(flight.position_m[:2] - crossing_xy))
    detection = {}
    for sensor in (Sensor.CAMERA, Sensor.RADAR):
        errors = np.array([np.asarray(d.position_m) - at(d.capture_time_s)[1:4]
                           for d in track.detections
                           if d.sensor == sensor and d.capture_time_s < crossing_t]).reshape(-1, 3)
        detection[sensor.name.lower()] = errors
    filtered = []
    for lead in FILTER_LEADS_S:
        prefix = Track(tuple(d for d in track.detections if d.capture_time_s <= crossing_t - lead))
        result = ekf.run(prefix)
        prediction = ekf.prediction(result)
        if prediction is None:
            filtered.append(None)
            continue
        state = at(result.time_s)
        filtered.append((100 * np.linalg.norm(result.x[:3] - state[1:4]),
                         np.linalg.norm(result.x[3:6] - state[4:7]),
                         100 * np.linalg.norm(np.subtract(prediction.point_m, crossing_xy))))
    return {"model_cm": model_cm, "detection": detection, "filtered": filtered}


def _axes(errors: np.ndarray) -> str:
    """Mean / spread per paper axis [cm], or '-' without detections."""
    if len(errors) == 0:
        return "-"
    return (f"{np.array2string(100 * errors.mean(0), precision=1)} / "
            f"{np.array2string(100 * errors.std(0), precision=1)}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--object", default="bottle", choices=sorted(OBJECTS))
    parser.add_argument("--throws", type=int, default=8)
    parser.add_argument("--seed", type=int, default=5, help="dataset seed (keep below 10000)")
    parser.add_argument("--localizer", default="colour", choices=("colour", "cnn", "cnn_mask"))
    args = parser.parse_args()
    sampler, path = watched_sampler(args.object, args.seed, args.localizer)
    nominal_k = sampler.cell.drag_constant_per_m
    ekf = DragEkf(sampler.scenario.predictor.ekf, nominal_k)
    print(f"{args.object}, {args.localizer} + radar, dataset seed {args.seed}, nominal k "
          f"{nominal_k:.4f} 1/m; errors in cm, velocity errors in m/s")
    print("throw | true-state flight to the plane, 0.4/0.3/0.2/0.1 s before | camera mean "
          "(X Y Z) / spread | radar mean / spread | EKF 0.3 s: position, velocity, crossing "
          "| EKF 0.2 s")
    rows = []
    for index in range(args.throws):
        row = throw_budget(sampler, path, index, ekf, nominal_k)
        rows.append(row)
        filters = " | ".join("-" if f is None else f"{f[0]:.1f}, {f[1]:.2f}, {f[2]:.1f}"
                             for f in row["filtered"])
        print(f"{index} | {' / '.join(f'{e:.1f}' for e in row['model_cm'])} | "
              f"{_axes(row['detection']['camera'])} | {_axes(row['detection']['radar'])} | "
              f"{filters}")
    model = np.median([r["model_cm"] for r in rows], axis=0)
    print("median true-state flight error [cm]: " + " / ".join(f"{e:.1f}" for e in model))
    for i, lead in enumerate(FILTER_LEADS_S):
        done = [r["filtered"][i] for r in rows if r["filtered"][i] is not None]
        if done:
            p, v, c = np.median(done, axis=0)
            print(f"median EKF {lead} s before: position {p:.1f} cm, velocity {v:.2f} m/s, "
                  f"crossing {c:.1f} cm ({len(done)} of {len(rows)} throws)")


if __name__ == "__main__":
    main()
