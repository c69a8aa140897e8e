"""Accuracy of the shipped (or given) CNN weights on freshly generated data, next to the
paper's baselines and our EKF.

    python benchmarks/cnn_accuracy.py [--frames N] [--throws N] [--seed S] [--workers W]
                                      [--localizer-weights F] [--predictor-weights F]
                                      [--keep DIR]

Generates N localisation frames and N throws' tracks with dataset seed S (the shipped
weights were trained on seed 1), then prints: the CNN localiser's 3D error next to the
colour filter's on the same frames, and the CNN predictor's intercept error next to
the ballistic fit's and the EKF's on the same track prefixes. Asserts nothing.
"""

import argparse
import json
import tempfile
from pathlib import Path

import numpy as np
from pydrake.math import RigidTransform

from drake_catch.learning.evaluation import localizer_metrics, predictor_metrics
from drake_catch.learning.generate import generate_dataset
from drake_catch.learning.localization_data import LocalizationDataConfig
from drake_catch.learning.shards import load_split, read_manifest
from drake_catch.learning.trajectory_data import TrajectoryDataConfig, prefix_samples
from drake_catch.networks.track_features import array_to_track
from drake_catch.networks.weights import DEFAULT_WEIGHTS, load_weights
from drake_catch.prediction.ekf import DragEkf
from drake_catch.scenario import Scenario
from drake_catch.world.aerodynamics import nominal_drag_per_m

SPLITS = ("train", "validation", "test")


def _everything(folder: Path, kind: str) -> dict:
    parts = [load_split(folder, split, kind) for split in SPLITS]
    return {key: np.concatenate([p[key] for p in parts]) for key in parts[0]}


def _dataset(kind, folder, config, total, workers):
    config.train, config.validation, config.test = total - 2, 1, 1
    generate_dataset(kind, folder, Scenario(), config, workers=workers)
    return _everything(folder, kind), read_manifest(folder)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=483)
    parser.add_argument("--throws", type=int, default=40)
    parser.add_argument("--seed", type=int, default=2)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--localizer-weights", type=Path, default=DEFAULT_WEIGHTS["localizer"])
    parser.add_argument("--predictor-weights", type=Path, default=DEFAULT_WEIGHTS["predictor"])
    parser.add_argument("--keep", type=Path, help="keep the generated datasets here")
    args = parser.parse_args()
    root = args.keep or Path(tempfile.mkdtemp(prefix="cnn_accuracy_"))
    report = {}
    if args.frames:
        frames, manifest = _dataset("localization", root / "localization",
                                    LocalizationDataConfig(seed=args.seed), args.frames,
                                    args.workers)
        model, metadata = load_weights(args.localizer_weights, "localizer")
        report["localizer"] = localizer_metrics(
            model, metadata, frames,
            RigidTransform(np.array(manifest["config"]["X_PC_believed"])),
            np.asarray(metadata["target_mean"]))
        config = manifest["config"]
        report["localizer"]["data"] = {key: config[key] for key in (
            "seed", "environments", "plain_cell_fraction")}
    if args.throws:
        tracks, _ = _dataset("trajectories", root / "trajectories",
                             TrajectoryDataConfig(seed=args.seed), args.throws, args.workers)
        scenario = Scenario()
        samples = prefix_samples(tracks["points"], tracks["length"], tracks["intercept_xy_m"],
                                 tracks["arrival_time_s"], scenario.predictor.min_points)
        model, metadata = load_weights(args.predictor_weights, "predictor")
        metrics = predictor_metrics(model, metadata, tracks["points"], samples,
                                    np.asarray(metadata["target_mean"]))
        ekf = DragEkf(scenario.predictor.ekf, nominal_drag_per_m(scenario))
        errors = []
        for i, n, target in zip(samples.track_index, samples.prefix_length, samples.targets):
            result = ekf.intercept(array_to_track(tracks["points"][i, :n]))
            error = np.nan if result is None else float(np.linalg.norm(
                np.asarray(result[0]) - target))
            errors.append(error)
        errors = np.array(errors)
        metrics["ekf_median_error_m"] = float(np.nanmedian(errors))
        metrics["ekf_answered_fraction"] = float(np.isfinite(errors).mean())
        report["predictor"] = metrics
    print(json.dumps(report, indent=1))
    print(f"datasets in {root}")


if __name__ == "__main__":
    main()
