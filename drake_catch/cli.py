"""The `drake-catch` command: simulate throws, write playback, draw the diagram.

Bad input gets one line on stderr naming what was wrong and what is allowed, and exit
code 2; nothing is simulated before the input has been checked.
"""

from __future__ import annotations

import argparse
import json
import logging
import math
import shutil
import subprocess
import sys
from dataclasses import asdict
from pathlib import Path

from tqdm import tqdm

from drake_catch.arguments import (
    UsageError,
    check_writable_file,
    check_writable_folder,
    whole_number,
)
from drake_catch.experiments.commands import add_commands as add_experiment_commands
from drake_catch.experiments.commands import run_experiment, run_report
from drake_catch.experiments.records import throw_record
from drake_catch.files import write_text_atomically
from drake_catch.lab.identify_command import add_command as add_identify_flight_command
from drake_catch.lab.identify_command import run_identify_flight
from drake_catch.learning.commands import add_commands as add_learning_commands
from drake_catch.learning.commands import (
    add_evaluate_localizers_command,
    run_dataset,
    run_evaluate_localizers,
    run_train,
)
from drake_catch.networks.errors import WeightsError
from drake_catch.recorded.command import add_command as add_evaluate_predictors_command
from drake_catch.recorded.command import run_evaluate_predictors
from drake_catch.registry import PREDICTORS, localizer_choices, track_predictors
from drake_catch.scenario import (
    MAX_DISTANCE_M,
    MIN_DISTANCE_M,
    Scenario,
    ScenarioError,
    dump_scenario,
    load_scenario,
    resolve_localizer,
    validate_distance,
)

EXIT_BAD_INPUT = 2


class _Parser(argparse.ArgumentParser):
    """argparse that reports errors in one line instead of usage plus error."""

    def error(self, message: str) -> None:  # noqa: D102
        raise UsageError(message)


def _distance(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected metres, got {text!r}") from None
    try:
        validate_distance(value, "--distance", "distance")
    except ScenarioError:
        raise argparse.ArgumentTypeError(
            f"expected {MIN_DISTANCE_M} to {MAX_DISTANCE_M} m (the cell is 9 m long), "
            f"got {text}") from None
    return value


def make_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="drake-catch", description=(
        "Simulate a Franka Panda catching a thrown Piglet (Catal et al.) in Drake."))
    parser.add_argument("--verbose", action="store_true", help=(
        "show Drake's INFO messages (such as Meshcat's address); may come anywhere on the "
        "command line"))
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    simulate = commands.add_parser("simulate", help="simulate throws and judge the catches")
    simulate.add_argument("--scenario", type=Path, help="scenario YAML (defaults built in)")
    simulate.add_argument("--distance", type=_distance, help=(
        "throwing distance in metres, release point to interception plane "
        "(default: the scenario's, 5.12 and 6.70 m in turn)"))
    simulate.add_argument("--seed", type=whole_number(0), help=(
        "seed of the first throw; throw i uses seed + i (default: the scenario's)"))
    simulate.add_argument("--throws", type=whole_number(1), default=1,
                          help="number of throws (default 1)")
    simulate.add_argument("--predictor", choices=PREDICTORS.names(), help=(
        "interception predictor: oracle (ground truth), ballistic (the paper's "
        "least-squares fit), ekf (drag-aware Kalman filter) or cnn (the paper's learned "
        "predictor); default: the scenario's"))
    simulate.add_argument("--localizer", choices=localizer_choices(), help=(
        "camera localiser: colour (the paper's HSV filter), cnn (the paper's learned "
        "localiser), cnn_mask (ours: a CNN marks Piglet's pixels, depth from the depth "
        "image) or none; auto picks colour for track predictors (the radar filter "
        "runs with it; see the scenario's camera, radar and perception sections)"))
    simulate.add_argument("--localizer-weights", type=Path, help=(
        "weights file for --localizer cnn or cnn_mask (default: models/cnn_localizer.pt, "
        "models/cnn_mask_localizer.pt)"))
    simulate.add_argument("--predictor-weights", type=Path, help=(
        "weights file for --predictor cnn (default: models/cnn_predictor.pt)"))
    simulate.add_argument("--frames", type=Path, help=(
        "write what the camera saw, per throw in <DIR>/seed<N>/: colour, false-colour "
        "depth, and the colour filter's mask with its detection"))
    simulate.add_argument("--html", type=Path, help=(
        "write a self-contained Meshcat playback here; with several throws, one file "
        "per throw named <stem>_seed<N>.html"))
    simulate.add_argument("--json", action="store_true", help="print one JSON object")

    diagram = commands.add_parser("diagram", help="write the diagram as Graphviz .dot and .svg")
    diagram.add_argument("--scenario", type=Path, help="scenario YAML (defaults built in)")
    diagram.add_argument("--predictor", choices=PREDICTORS.names(), help="as for simulate")
    diagram.add_argument("--localizer", choices=localizer_choices(), help="as for simulate")
    diagram.add_argument("--localizer-weights", type=Path, help="as for simulate")
    diagram.add_argument("--predictor-weights", type=Path, help="as for simulate")
    diagram.add_argument("--out", type=Path, default=Path("diagrams"),
                         help="output folder (default diagrams/)")
    calibrate = commands.add_parser("calibrate", help=(
        "calibrate the camera's pose against a surveyed target (and, with --radar-throws, "
        "the radar's against the camera over throws); write the scenario with the "
        "calibration error that remains"))
    calibrate.add_argument("--scenario", type=Path, help="scenario YAML (defaults built in)")
    calibrate.add_argument("--out", type=Path, required=True,
                           help="the calibrated scenario YAML to write")
    calibrate.add_argument("--stations", type=whole_number(4), default=80,
                           help="surveyed target positions (default 80)")
    calibrate.add_argument("--seed", type=whole_number(0), default=0,
                           help="seed of the stations and of the sensor noise; the radar's "
                           "calibration throws use seeds SEED, SEED+1, ... (default 0: "
                           "tuning block)")
    calibrate.add_argument("--radar-throws", type=whole_number(0), default=0,
                           help="also calibrate the radar against the camera over this many "
                           "throws (default 0: the radar keeps its pose; about 1 deg is "
                           "what 8-10 throws reach)")
    add_identify_flight_command(commands)
    add_learning_commands(commands)
    add_evaluate_localizers_command(commands)
    add_experiment_commands(commands)
    add_evaluate_predictors_command(commands)
    return parser


def _pose_error_text(error) -> str:
    return (f"{math.hypot(*error.translation_m) * 100:.1f} cm, "
            f"{max(abs(v) for v in error.rotation_deg):.2f} deg")


def run_calibrate(args) -> int:
    scenario = _scenario_from(args.scenario)
    check_writable_file(args.out, "--out")
    from drake_catch.lab.calibration import calibrate_camera, calibrate_radar

    before = scenario.camera.calibration_error
    result = calibrate_camera(scenario, stations=args.stations, seed=args.seed)
    scenario.camera.calibration_error = result.residual_error
    print(f"camera: believed pose off by {_pose_error_text(before)} (largest angle); "
          f"after calibration on {result.stations_used} of {args.stations} stations: "
          f"{_pose_error_text(result.residual_error)} (fit residual "
          f"{result.rms_residual_m * 100:.1f} cm RMS)")
    if args.radar_throws:
        before = scenario.radar.calibration_error
        try:
            radar = calibrate_radar(scenario, throws=args.radar_throws, seed=args.seed)
        except ValueError as error:
            raise UsageError(f"radar calibration: {error}") from None
        scenario.radar.calibration_error = radar.residual_error
        print(f"radar: believed pose off by {_pose_error_text(before)}; after calibration "
              f"against the camera over {radar.throws_used} of {args.radar_throws} throws "
              f"({radar.points_used} points): {_pose_error_text(radar.residual_error)} (fit "
              f"residual {radar.rms_residual_m * 100:.1f} cm RMS)")
    write_text_atomically(args.out, dump_scenario(scenario))
    print(f"wrote {args.out}")
    return 0


def _html_paths(html: Path, seeds: list[int]) -> list[Path]:
    if len(seeds) == 1:
        return [html]
    return [html.with_name(f"{html.stem}_seed{seed}{html.suffix or '.html'}") for seed in seeds]


def _summary_line(index: int, total: int, record: dict) -> str:
    def ms(value):
        return "  n/a " if value is None else f"{1000 * value:5.0f}"
    miss = record["miss_distance_m"]
    peak = max(record["peak_joint_speed_ratio_in_flight"])
    line = (
        f"throw {index + 1}/{total}  seed {record['seed']:<4d} {record['distance_m']:.2f} m  "
        f"{'CAUGHT' if record['caught'] else 'missed'} ({record['outcome']})  "
        f"miss {'n/a' if miss is None else f'{100 * miss:.1f} cm'}  "
        f"flight {ms(record['time_of_flight_s'])} ms  "
        f"goal reached {ms(record['time_to_goal_s'])} ms  "
        f"peak joint speed {100 * peak:.0f} % of limit in flight, "
        f"{100 * max(record['peak_joint_speed_ratio']):.0f} % in all  "
        f"peak external torque {max(record['peak_external_torque_nm']):.0f} N m, force "
        f"{max(record['peak_external_wrench'][:3]):.0f} N"
        + (f"  safety: {record['safety_violation']} at "
           f"{1000 * record['safety_violation_time_s']:.0f} ms"
           if record["safety_violation"] else "  safety: within limits"))
    if record["localizer"] != "none":
        error = record["final_intercept_error_m"]
        line += (f"  detections camera {record['detections_camera']} radar "
                 f"{record['detections_radar']}  final estimate off by "
                 f"{'n/a' if error is None else f'{100 * error:.1f} cm'}")
    return line


def _scenario_from(path: Path | None) -> Scenario:
    return load_scenario(path) if path else Scenario()


def run_simulate(args) -> int:
    scenario = _scenario_from(args.scenario)
    _apply_pipeline_flags(scenario, args)
    if args.frames is not None:
        if resolve_localizer(scenario) != "colour":
            raise UsageError("--frames draws the colour filter's mask: use --localizer colour")
        check_writable_folder(args.frames, "--frames")
    first_seed = scenario.seed if args.seed is None else args.seed
    seeds = [first_seed + i for i in range(args.throws)]
    html_paths = _html_paths(args.html, seeds) if args.html else []
    for path in html_paths:
        check_writable_file(path, "--html")

    # Imported here so that `--help` and bad input answer without loading Drake's plant.
    from pydrake.geometry import Meshcat

    from drake_catch.cell import build_cell
    from drake_catch.playback import write_html_atomically

    meshcat = Meshcat() if html_paths else None
    cell = build_cell(scenario, meshcat=meshcat, frames_dir=args.frames)
    distances = scenario.throw.distances_m
    records = []
    # Several throws: a progress bar on stderr (stdout stays the summary or the JSON).
    bar = tqdm(total=len(seeds), unit="throw", desc="simulate", file=sys.stderr,
               disable=len(seeds) < 2, dynamic_ncols=True)
    for i, seed in enumerate(seeds):
        distance = args.distance if args.distance is not None else distances[seed % len(distances)]
        throw = cell.sample_throw(distance, seed)
        result = cell.simulate(throw, record=bool(html_paths))
        record = throw_record(throw, result, scenario)
        records.append(record)
        if html_paths:
            write_html_atomically(meshcat.StaticHtml(), html_paths[i])
        if not args.json:
            bar.write(_summary_line(i, len(seeds), record), file=sys.stdout)
        caught = sum(r["caught"] for r in records)
        bar.set_postfix_str(f"caught {caught}/{len(records)}", refresh=False)
        bar.update(1)
    bar.close()
    caught = sum(r["caught"] for r in records)
    rate = caught / len(records)
    if args.json:
        print(json.dumps({"catch_rate": rate, "throws": records,
                          "scenario": asdict(scenario)}))
    else:
        print(f"catch rate: {caught}/{len(records)} ({100 * rate:.0f} %)")
        reflexes = sum(r["outcome"] == "reflex" for r in records)
        violations = sum(r["safety_violation"] is not None for r in records)
        state = "on" if scenario.judge.robot_safety else "off"
        print(f"robot safety {state}: {reflexes} reflex, {violations} of {len(records)} "
              "throws broke a Franka limit (joint speed, external torque or force)")
        for path in html_paths:
            print(f"playback: {path}")
    return 0


def _apply_pipeline_flags(scenario: Scenario, args) -> None:
    """--predictor and --localizer over the scenario, checked for consistency."""
    if args.predictor:
        scenario.predictor.name = args.predictor
    if args.localizer:
        scenario.perception.localizer = args.localizer
    if scenario.predictor.name in track_predictors() and resolve_localizer(scenario) == "none":
        raise UsageError(f"--predictor {scenario.predictor.name} needs a localiser: "
                         "use --localizer colour, cnn or cnn_mask")
    if args.localizer_weights is not None:
        localizer = resolve_localizer(scenario)
        if localizer not in ("cnn", "cnn_mask"):
            raise UsageError("--localizer-weights is for --localizer cnn or cnn_mask")
        if localizer == "cnn":
            scenario.perception.cnn_weights = str(args.localizer_weights)
        else:
            scenario.perception.cnn_mask_weights = str(args.localizer_weights)
    if args.predictor_weights is not None:
        if scenario.predictor.name != "cnn":
            raise UsageError("--predictor-weights is for --predictor cnn")
        scenario.predictor.cnn_weights = str(args.predictor_weights)


def run_diagram(args) -> int:
    scenario = _scenario_from(args.scenario)
    _apply_pipeline_flags(scenario, args)
    out = args.out
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out {out}: is a file, expected a folder")
    dot = shutil.which("dot")
    if dot is None:
        raise UsageError("Graphviz 'dot' not found: install it (apt-get install graphviz)")
    from drake_catch.cell import build_cell

    cell = build_cell(scenario)
    out.mkdir(parents=True, exist_ok=True)
    dot_path = out / "catching_cell.dot"
    svg_path = out / "catching_cell.svg"
    dot_path.write_text(cell.diagram.GetGraphvizString(max_depth=1))
    subprocess.run([dot, "-Tsvg", str(dot_path), "-o", str(svg_path)], check=True)
    print(f"wrote {dot_path} and {svg_path}")
    return 0


def _quiet_drake(argv: list[str]) -> list[str]:
    """Drake's INFO lines (Meshcat's address, ...) only with --verbose, wherever it is."""
    verbose = "--verbose" in argv
    logging.getLogger("drake").setLevel(logging.INFO if verbose else logging.WARNING)
    return [arg for arg in argv if arg != "--verbose"]


def main(argv: list[str] | None = None) -> int:
    try:
        args = make_parser().parse_args(_quiet_drake(sys.argv[1:] if argv is None else argv))
        if args.command == "simulate":
            return run_simulate(args)
        if args.command == "dataset":
            return run_dataset(args, _scenario_from)
        if args.command == "train":
            return run_train(args)
        if args.command == "experiment":
            return run_experiment(args)
        if args.command == "report":
            return run_report(args)
        if args.command == "calibrate":
            return run_calibrate(args)
        if args.command == "identify-flight":
            return run_identify_flight(args, _scenario_from)
        if args.command == "evaluate-localizers":
            return run_evaluate_localizers(args, _scenario_from)
        if args.command == "evaluate-predictors":
            return run_evaluate_predictors(args)
        return run_diagram(args)
    except (UsageError, ScenarioError, WeightsError) as error:
        print(f"drake-catch: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("drake-catch: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
