"""`drake-catch dataset ...` and `drake-catch train ...`: the learned pipeline's commands."""

from __future__ import annotations

import argparse
import json
import re
from pathlib import Path

from drake_catch.arguments import (
    UsageError,
    check_writable_folder,
    finite_number,
    whole_number,
)
from drake_catch.commands.parsing import scenario_from
from drake_catch.learning.errors import DatasetError
from drake_catch.learning.generate import generate_dataset
from drake_catch.learning.localization_data import KIND as LOCALIZATION
from drake_catch.learning.localization_data import LocalizationDataConfig
from drake_catch.learning.localizer_comparison import (
    ComparisonConfig,
    compare_localizers,
    markdown_table,
    write_report,
)
from drake_catch.learning.shards import split_like_paper
from drake_catch.learning.trajectory_data import KIND as TRAJECTORIES
from drake_catch.learning.trajectory_data import TrajectoryDataConfig
from drake_catch.registry import LOCALIZERS

PAPER_LOCALIZATION_SPLIT = (5437, 376, 483)
PAPER_TRAJECTORY_SPLIT = (379, 40, 40)


def _count(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 3:
        raise argparse.ArgumentTypeError(
            f"expected at least 3 (one sample each for train, validation, test), got {value}")
    return value


def _positive(kind):
    def parse(text: str):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
        if not value > 0:
            raise argparse.ArgumentTypeError(f"expected a positive number, got {text}")
        return value
    return parse


_fraction = finite_number(lambda v: 0.0 <= v <= 1.0, "a fraction in [0, 1]")


def add_commands(commands) -> None:
    """Adds the `dataset` and `train` sub-commands to the CLI's sub-parsers."""
    dataset = commands.add_parser("dataset", help="generate a training dataset (resumable)")
    kinds = dataset.add_subparsers(dest="dataset_kind", required=True,
                                   parser_class=type(dataset))
    loc = kinds.add_parser("localization", help=(
        "rendered RGB-D frames of thrown Piglets with (x, y, z) labels"))
    loc.add_argument("--samples", type=_count, help=(
        "frames in all, split like the paper (default: the paper's 5437/376/483)"))
    loc.add_argument("--labels", choices=("truth", "colour"), default="truth", help=(
        "label source: ground truth, or the colour filter as in the paper (default truth)"))
    loc.add_argument("--height", type=_positive(int), default=120,
                     help="stored (network input) height in pixels (default 120)")
    loc.add_argument("--width", type=_positive(int), default=160,
                     help="stored (network input) width in pixels (default 160)")
    loc.add_argument("--environments", type=whole_number(0), default=64, help=(
        "random lab conditions (lights, backdrops) besides the plain cell (default 64)"))
    loc.add_argument("--plain-fraction", type=_fraction, default=0.25, help=(
        "share of frames in the plain cell the closed loop renders (default 0.25)"))
    trajectories = kinds.add_parser("trajectories", help=(
        "tracks of simulated throws (both sensors, baseline filters) with true intercepts"))
    trajectories.add_argument("--throws", type=_count, help=(
        "throws in all, split like the paper (default: the paper's 379/40/40)"))
    trajectories.add_argument("--localizer", choices=LOCALIZERS.names(), default="colour", help=(
        "camera localiser whose detections make the tracks (default colour, as the paper)"))
    for parser in (loc, trajectories):
        parser.add_argument("--out", type=Path, required=True, help="dataset folder")
        parser.add_argument("--seed", type=whole_number(0), default=1,
                            help="dataset seed (default 1)")
        parser.add_argument("--workers", type=_positive(int), default=1, help=(
            "worker processes (default 1)"))
        parser.add_argument("--scenario", type=Path, help="scenario YAML (defaults built in)")
        parser.add_argument("--shard-size", type=_positive(int), help=(
            "samples per shard, the unit of resuming (default 128 frames, 8 throws)"))

    train = commands.add_parser("train", help="train a network on a dataset")
    train.add_argument("network", choices=("localizer", "segmenter", "predictor"), help=(
        "localizer: the paper's CNN localiser; segmenter: the network of the cnn_mask "
        "localiser (ours); predictor: the paper's CNN predictor"))
    train.add_argument("--data", type=Path, nargs="+", required=True, help=(
        "dataset folder; the predictor takes several trajectory datasets and trains on "
        "their splits together (tracks of different localisers, say)"))
    train.add_argument("--weights", type=Path, required=True, help=(
        "the weights file to write (models/NAME.pt); NAME.json (test metrics), NAME.png "
        "(learning curve) and NAME.checkpoint.pt (for resuming) go beside it"))
    train.add_argument("--epochs", type=_positive(int), default=200,
                       help="epochs (default 200, the paper's)")
    train.add_argument("--batch-size", type=_positive(int), help=(
        "batch size (default 32 for the localiser and the segmenter, 256 for the "
        "predictor)"))
    train.add_argument("--learning-rate", type=_positive(float), default=1e-4,
                       help="Adam learning rate (default 1e-4, the paper's)")
    train.add_argument("--seed", type=whole_number(0), default=0, help="training seed (default 0)")
    train.add_argument("--patience", type=whole_number(0), default=0, help=(
        "stop after this many epochs without a better validation loss (default 0: never)"))
    train.add_argument("--time-limit-min", type=_positive(float), help=(
        "stop (and checkpoint) after this many minutes; run again to resume"))
    train.add_argument("--threads", type=_positive(int), help=(
        "torch CPU threads (default: all cores)"))
    train.add_argument("--camera-noise-from", type=Path, help=(
        "predictor: add the camera-point errors of these localiser weights (their validation "
        "residual covariance) to every second augmented training track"))
    train.add_argument("--window", type=whole_number(3), default=10, help=(
        "predictor: track points per input (default 10, the paper's; a scenario uses other "
        "weights with predictor.cnn_window)"))
    train.add_argument("--normalise-inputs", action="store_true", help=(
        "predictor: standardise each input feature (ours; the paper's network sees raw "
        "metres and seconds)"))
    train.add_argument("--augment", action="store_true", help=(
        "localiser: mirror half the training frames left-right (the label moved with them) "
        "and scale their colour channels at random (ours; off: the paper's recipe)"))
    train.add_argument("--label-check-m", type=float, default=None, help=(
        "localiser on colour labels: train only on frames where the colour filter "
        "succeeded, as a labeller checking it keeps them (Piglet found where in view, "
        "within this distance of its true centre, nothing where not)"))
    train.add_argument("--init-from", type=Path, help=(
        "start from these weights (same network and input) instead of random ones"))


def add_evaluate_localizers_command(commands) -> None:
    evaluate = commands.add_parser("evaluate-localizers", help=(
        "camera localisers side by side on freshly rendered frames, optionally over a sweep "
        "of the colour exposure (motion blur)"))
    evaluate.add_argument("--out", type=Path, required=True, help=(
        "folder for the report: NAME.json and NAME.md (the table)"))
    evaluate.add_argument("--name", default="localizer_comparison", help=(
        "the report's file name without suffix (default localizer_comparison)"))
    evaluate.add_argument("--scenario", type=Path, help="scenario YAML (defaults built in)")
    evaluate.add_argument("--localizers", nargs="+", choices=LOCALIZERS.names(),
                          default=list(LOCALIZERS.names()), help="localisers (default: all)")
    evaluate.add_argument("--samples", type=_positive(int), default=200,
                          help="frames per exposure (default 200)")
    evaluate.add_argument("--seed", type=whole_number(0), default=31, help=(
        "frame seed (default 31; the shipped networks were trained on seeds 1, 3, 11)"))
    evaluate.add_argument("--environments", type=whole_number(0), default=0, help=(
        "random lab conditions besides the plain cell (default 0: the loop's own scene)"))
    evaluate.add_argument("--exposures-ms", type=finite_number(lambda v: v >= 0, "a number "
                          ">= 0"), nargs="+", help=(
        "colour exposures to sweep [ms] (default: the scenario's)"))
    evaluate.add_argument("--strong-blur-px", type=_positive(float), default=8.0,
                          help="blur reported on its own (default 8 px)")


def run_evaluate_localizers(args) -> int:
    scenario = scenario_from(args.scenario)
    check_writable_folder(args.out, "--out")
    if not re.fullmatch(r"[\w.-]+", args.name):
        raise UsageError(f"--name {args.name!r}: expected a file name (letters, digits, "
                         "_ . -)")
    frame_ms = 1000.0 / scenario.camera.fps
    for value in args.exposures_ms or []:
        if value >= frame_ms:
            raise UsageError(f"--exposures-ms {value:g}: expected less than the frame "
                             f"period, {frame_ms:.1f} ms")
    config = ComparisonConfig(
        localizers=list(dict.fromkeys(args.localizers)), samples=args.samples, seed=args.seed,
        environments=args.environments, strong_blur_px=args.strong_blur_px,
        exposures_s=[v / 1000.0 for v in args.exposures_ms] if args.exposures_ms else None)
    report = compare_localizers(scenario, config, show_progress=not args.quiet)
    write_report(report, args.out / f"{args.name}.json")
    print(markdown_table(report), end="")
    return 0


def run_dataset(args) -> int:
    scenario = scenario_from(args.scenario)
    check_writable_folder(args.out, "--out")
    if args.dataset_kind == "localization":
        config = LocalizationDataConfig(seed=args.seed, labels=args.labels,
                                        height=args.height, width=args.width,
                                        environments=args.environments,
                                        plain_cell_fraction=args.plain_fraction)
        if args.samples is not None:
            config.train, config.validation, config.test = split_like_paper(
                args.samples, PAPER_LOCALIZATION_SPLIT)
        kind = LOCALIZATION
    else:
        config = TrajectoryDataConfig(seed=args.seed, localizer=args.localizer)
        if args.throws is not None:
            config.train, config.validation, config.test = split_like_paper(
                args.throws, PAPER_TRAJECTORY_SPLIT)
        kind = TRAJECTORIES
    if args.shard_size is not None:
        config.shard_size = args.shard_size
    try:
        manifest = generate_dataset(kind, args.out, scenario, config, workers=args.workers,
                                    show_progress=not args.quiet)
    except DatasetError as error:
        raise UsageError(str(error)) from None
    counts = ", ".join(f"{split} {n}" for split, n in manifest["splits"].items())
    print(f"{kind} dataset in {args.out}: {counts} ({len(manifest['shards'])} shards)")
    return 0


def run_train(args) -> int:
    from drake_catch.learning.training import TrainingOptions, train_network  # torch

    if args.weights.exists() and args.weights.is_dir():
        raise UsageError(f"--weights {args.weights}: is a folder, expected a weights file path")
    parent = args.weights.parent if str(args.weights.parent) else Path(".")
    if not parent.is_dir():
        raise UsageError(f"--weights {args.weights}: folder {parent} does not exist")
    options = TrainingOptions(epochs=args.epochs, batch_size=args.batch_size,
                              learning_rate=args.learning_rate, seed=args.seed,
                              patience=args.patience, time_limit_min=args.time_limit_min,
                              threads=args.threads, show_progress=not args.quiet,
                              camera_noise_from=args.camera_noise_from,
                              init_from=args.init_from, window=args.window,
                              normalise_inputs=args.normalise_inputs,
                              augment=args.augment, label_check_m=args.label_check_m)
    try:
        report = train_network(args.network, args.data, args.weights, options)
    except DatasetError as error:
        raise UsageError(str(error)) from None
    print(json.dumps(report["summary"]))
    return 0
