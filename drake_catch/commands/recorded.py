"""`drake-catch evaluate-predictors`: each predictor on recorded throws, no simulator."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from drake_catch.arguments import (
    UsageError,
    check_writable_folder,
    non_negative_number,
    positive_number,
)
from drake_catch.files import write_bytes_atomically, write_text_atomically
from drake_catch.recorded.evaluation import (
    Sampling,
    evaluate_flight,
    make_estimators,
    markdown_report,
    offline_predictor_names,
    plot_errors,
    result_dict,
    summarise,
)
from drake_catch.recorded.flights import Plane, take_flights
from drake_catch.recorded.formats import RecordingError, Up, read_recordings
from drake_catch.scenario import Scenario
from drake_catch.world.aerodynamics import nominal_drag_per_m

SUFFIXES = (".csv", ".tsv")


def add_command(commands) -> None:
    """Adds `evaluate-predictors` to the CLI's sub-parsers."""
    command = commands.add_parser("evaluate-predictors", help=(
        "run each predictor on recorded throws (generic CSV, OptiTrack Motive CSV, "
        "Qualisys TSV) sampled like our sensors; report the crossing error per lead time"))
    command.add_argument("recordings", type=Path, metavar="FILE_OR_DIR", help=(
        "a trajectory file, or a folder of them (*.csv, *.tsv, sub-folders searched); "
        "a take without a free flight is said and skipped"))
    command.add_argument("--out", type=Path, required=True, help=(
        "folder for results.json, report.md and errors.png"))
    command.add_argument("--rate-hz", type=positive_number, default=30.0, help=(
        "sensor rate (default 30, the D435's)"))
    command.add_argument("--noise-m", type=non_negative_number, default=0.01, help=(
        "Gaussian noise per axis [m] (default 0.01)"))
    command.add_argument("--latency-s", type=non_negative_number, default=0.0, help=(
        "predictor latency [s]: the prediction available L before the crossing uses "
        "detections up to L + latency before it (default 0)"))
    command.add_argument("--lead-s", type=non_negative_number, nargs="+",
                         default=[0.1, 0.2, 0.3, 0.5], help=(
                             "lead times before the crossing [s] (default 0.1 0.2 0.3 0.5)"))
    command.add_argument("--plane", type=str, default="auto", help=(
        "the vertical plane whose crossing is predicted: auto (across the travel, 50 ms "
        "before the free flight ends) or AXIS=METRES in the recording's frame (x=2.5)"))
    command.add_argument("--up", type=str, help=(
        "the recording's up axis (+x ... -z); default: the file's (generic CSV); for "
        "Motive and Qualisys, gravity's direction in each body's motion (else +y, +z)"))
    command.add_argument("--body", type=str, help=(
        "the rigid body or marker to use (default: every one, searched for free flights; "
        "Motive renumbers a marker each time it is lost)"))
    command.add_argument("--predictors", nargs="+", choices=offline_predictor_names(),
                         default=list(offline_predictor_names()), help="predictors (default: all)")
    command.add_argument("--drag-per-m", type=non_negative_number, help=(
        "the EKF's nominal drag constant k = rho Cd A / 2m [1/m] (default: our Piglet's; "
        "a tennis ball is about 0.02)"))
    command.add_argument("--seed", type=int, default=0, help="noise and phase seed (default 0)")


def recording_paths(path: Path) -> list[Path]:
    """The file, or every *.csv and *.tsv in the folder and its sub-folders."""
    if path.is_dir():
        files = sorted(p for p in path.rglob("*") if p.is_file()
                       and p.suffix.lower() in SUFFIXES)
        if not files:
            raise UsageError(f"{path}: no *.csv or *.tsv trajectory files in the folder "
                             "or its sub-folders")
        return files
    if not path.exists():
        raise UsageError(f"{path}: no such file or folder")
    return [path]


def piglet_drag_per_m() -> float:
    """Our Piglet's k from its model file's mass and the default aerodynamics."""
    return nominal_drag_per_m(Scenario())


def run_evaluate_predictors(args) -> int:
    paths = recording_paths(args.recordings)
    plane = Plane.parse(args.plane)
    up = Up.parse(args.up, "--up") if args.up else None
    check_writable_folder(args.out, "--out")
    sampling = Sampling(args.rate_hz, args.noise_m, args.latency_s,
                        tuple(sorted(set(args.lead_s))), args.seed)
    flights, used, skipped = _flights_of_takes(paths, up, args.body, plane)
    drag = args.drag_per_m if args.drag_per_m is not None else piglet_drag_per_m()
    names = tuple(args.predictors)
    estimators = make_estimators(names, drag)
    rng = np.random.default_rng(args.seed)
    results = [evaluate_flight(flight, estimators, sampling, rng) for flight in flights]
    summary = summarise(results, names, sampling)
    data = {"sampling": {"rate_hz": sampling.rate_hz, "noise_m": sampling.noise_m,
                         "latency_s": sampling.latency_s,
                         "lead_times_s": list(sampling.lead_times_s), "seed": sampling.seed},
            "ekf_drag_per_m": drag, "plane": args.plane,
            "files": [str(p) for p in used], "skipped": skipped,
            "takes": {"files": len(paths), "with_flights": len(used)}, "summary": summary,
            "flights": [result_dict(r) for r in results]}
    write_text_atomically(args.out / "results.json", json.dumps(data, indent=1) + "\n")
    write_text_atomically(args.out / "report.md", markdown_report(
        summary, results, sampling, drag, [str(p) for p in used]))
    plot_path = args.out / ".errors.png"
    plot_errors(summary, names, plot_path)
    write_bytes_atomically(args.out / "errors.png", plot_path.read_bytes())
    plot_path.unlink()
    for row in summary:
        median = "-" if row["median_m"] is None else f"{100 * row['median_m']:.1f} cm"
        print(f"{row['predictor']:>9}  lead {row['lead_s']:.2f} s  answered "
              f"{row['answered']}/{row['flights']}  median error {median}")
    print(f"{len(flights)} flights from {len(used)} of {len(paths)} takes"
          + (f" ({len(skipped)} without a free flight, skipped)" if skipped else ""))
    print(f"report: {args.out / 'report.md'}")
    return 0


def _flights_of_takes(paths: list[Path], up, body, plane):
    """The flights of every take; a take without one is said in a line and skipped.

    Every marker or body of a take is searched unless --body names one; a file that is
    not a recording stops the run (bad input). None of the takes flying is an error.
    """
    flights, used, skipped = [], [], {}
    for path in paths:
        found, reason = take_flights(read_recordings(path, up, body), plane)
        if found:
            flights += found
            used.append(path)
        else:
            skipped[str(path)] = reason
            if len(paths) > 1:
                print(f"drake-catch: {path}: skipped, {reason}", file=sys.stderr)
    if not flights:
        first = next(iter(skipped.values()))
        raise RecordingError(first if len(paths) == 1 else
                             f"no take of {len(paths)} has a free flight; the first: {first}")
    return flights, used, skipped


__all__ = ["RecordingError", "add_command", "run_evaluate_predictors"]
