"""Every predictor on every trajectory dataset's test tracks: does a predictor learn the
errors of the localiser whose tracks it was trained on?

    python benchmarks/predictor_cross_evaluation.py --data DIR [DIR ...]
        [--weights F ...]
        [--out examples/results/predictor_cross_evaluation/predictor_cross_evaluation]

For each dataset (its manifest names the localiser that made the tracks) and each
predictor's weights, the intercept error on the dataset's test throws, all prefixes and
300 ms before the crossing and the last prefix, next to the paper's ballistic fit on the
same prefixes. Writes `<out>.json` and `<out>.md`; asserts nothing.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from drake_catch.assets import MODELS_DIR as MODELS
from drake_catch.learning.evaluation import predictor_metrics
from drake_catch.learning.shards import load_split
from drake_catch.learning.trajectory_data import KIND, dataset_summary, prefix_samples
from drake_catch.networks.weights import load_weights
from drake_catch.scenario import PredictorConfig

REPORTS = (Path(__file__).resolve().parents[1] / "examples" / "results"
           / "predictor_cross_evaluation")
# Shipped weights made before 0.12.0 do not name their datasets; their model cards do.
CARDS_DATASETS = {"cnn_predictor.pt": "colour tracks (seed 1)",
                  "cnn_predictor_long.pt": "cnn_mask tracks (seed 21)"}


def tracks_label(dataset: dict) -> str:
    """'colour tracks (seed 1)', with the object named when it is not Piglet."""
    thrown = dataset.get("object", "piglet")
    of = "" if thrown == "piglet" else f"{thrown} "
    return f"{dataset.get('localizer', '?')} {of}tracks (seed {dataset.get('seed')})"


def evaluate(datasets: list[Path], weights: list[Path]) -> dict:
    """{"datasets": [...], "predictors": [...], "results": [[metrics per dataset] per weights]}."""
    min_points = PredictorConfig().min_points
    described, tests = [], []
    for folder in datasets:
        described.append(dataset_summary(folder))
        tests.append(load_split(folder, "test", KIND))
    predictors, results = [], []
    for path in weights:
        model, metadata = load_weights(path, "predictor")
        window = int(metadata.get("window", 10))
        # Weights before 0.12.0 do not name their datasets (their cards do).
        trained_on = [tracks_label(d) for d in metadata.get("datasets", [])]
        trained_on = " + ".join(trained_on) or CARDS_DATASETS.get(path.name, "not recorded")
        predictors.append({"weights": path.name, "window": window, "trained_on": trained_on})
        row = []
        for test in tests:
            samples = prefix_samples(test["points"], test["length"], test["intercept_xy_m"],
                                     test["arrival_time_s"], min_points, window)
            row.append(predictor_metrics(model, metadata, test["points"], samples,
                                         metadata["target_mean"]))
        results.append(row)
    return {"datasets": described, "predictors": predictors, "results": results}


def markdown(report: dict) -> str:
    def cm(value) -> str:
        return "n/a" if value is None else f"{100 * value:.1f}"

    heads = [tracks_label(d) for d in report["datasets"]]
    lines = ["Median intercept error on each dataset's test throws, cm: all prefixes /"
             " 300 ms before the crossing / last prefix.", "",
             "| predictor | trained on | " + " | ".join(heads) + " |",
             "|---|---|" + "---|" * len(heads)]
    for predictor, row in zip(report["predictors"], report["results"]):
        cells = [f"{cm(m['cnn_median_error_m'])} / {cm(m['cnn_median_error_300ms_before_m'])}"
                 f" / {cm(m['cnn_median_error_last_prefix_m'])}" for m in row]
        lines.append(f"| `{predictor['weights']}` (window {predictor['window']}) | "
                     f"{predictor['trained_on']} | " + " | ".join(cells) + " |")
    fits = [f"{cm(m['ballistic_median_error_m'])} / "
            f"{cm(m['ballistic_median_error_300ms_before_m'])} / "
            f"{cm(m['ballistic_median_error_last_prefix_m'])}"
            for m in report["results"][0]]
    lines.append("| the paper's ballistic fit (the same prefixes) | - | " + " | ".join(fits)
                 + " |")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, nargs="+", required=True,
                        help="trajectory dataset folders")
    parser.add_argument("--weights", type=Path, nargs="*",
                        default=sorted(p for p in MODELS.glob("cnn_predictor*.pt")
                                       if not p.name.endswith(".checkpoint.pt")),
                        help="predictor weights (default: every models/cnn_predictor*.pt)")
    parser.add_argument("--out", type=Path, default=REPORTS / "predictor_cross_evaluation",
                        help="writes <out>.json and <out>.md")
    args = parser.parse_args()
    report = evaluate(args.data, args.weights)
    args.out.with_suffix(".json").write_text(json.dumps(report, indent=1) + "\n")
    table = markdown(report)
    args.out.with_suffix(".md").write_text(table)
    print(table)


if __name__ == "__main__":
    main()
