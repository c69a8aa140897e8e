"""Localiser weights on a localisation dataset's test split, next to the colour filter.

    python benchmarks/localizer_test_split.py --data DIR --weights F [--weights F ...]

DIR is a `drake-catch dataset localization` folder; each weights file (the paper's CNN
localiser) runs on its test frames, through the dataset's believed camera pose. Prints
one row per file and one for the colour filter, against the true positions: median and
95th-percentile 3D error, detections more than 20 cm off, and the detection rate.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from pydrake.math import RigidTransform

from drake_catch.learning.evaluation import localizer_metrics
from drake_catch.learning.shards import load_split, read_manifest
from drake_catch.networks.weights import load_weights


def cm(value) -> str:
    return "n/a" if value is None else f"{100 * value:.1f}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, required=True)
    parser.add_argument("--weights", type=Path, action="append", required=True)
    args = parser.parse_args()
    test = load_split(args.data, "test", "localization")
    X_PC = RigidTransform(np.array(read_manifest(args.data)["config"]["X_PC_believed"]))
    print(f"{args.data}: {len(test['truth_P'])} test frames, "
          f"{int(test['truth_present'].sum())} with Piglet in view")
    print("| localiser | median [cm] | p95 [cm] | over 20 cm | detection rate |")
    print("|---|---|---|---|---|")
    metrics = None
    for weights in args.weights:
        model, metadata = load_weights(weights, "localizer")
        metrics = localizer_metrics(model, metadata, test, X_PC,
                                    np.asarray(metadata["target_mean"]))
        print(f"| {weights.name} | {cm(metrics['cnn_median_error_m'])} "
              f"| {cm(metrics['cnn_p95_error_m'])} | {metrics['cnn_over_20cm']:.0%} "
              f"| {metrics['cnn_detection_rate']:.0%} |")
    print(f"| the colour filter | {cm(metrics['colour_filter_median_error_m'])} "
          f"| {cm(metrics['colour_filter_p95_error_m'])} "
          f"| {metrics['colour_filter_over_20cm']:.0%} "
          f"| {metrics['colour_filter_detection_rate']:.0%} |")


if __name__ == "__main__":
    main()
