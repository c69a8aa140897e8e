"""`drake-catch simulate`: throws through the cell, judged, with playbacks on request."""

from __future__ import annotations

import json
import sys
from dataclasses import asdict
from pathlib import Path

from pydrake.geometry import Meshcat
from tqdm import tqdm

from drake_catch.arguments import (
    UsageError,
    check_writable_file,
    check_writable_folder,
    whole_number,
)
from drake_catch.cell import build_cell
from drake_catch.commands.lcm_cell import lcm_url, run_simulate_over_lcm
from drake_catch.commands.parsing import apply_pipeline_flags, distance, scenario_from
from drake_catch.experiments.records import throw_record
from drake_catch.playback import playback_page, write_html_atomically
from drake_catch.registry import PREDICTORS, localizer_choices
from drake_catch.scenario import resolve_localizer


def add_commands(commands) -> None:
    """Adds `simulate` to the CLI's sub-parsers."""
    simulate = commands.add_parser("simulate", help="simulate throws and judge the catches")
    simulate.add_argument("--scenario", type=Path, help="scenario YAML (defaults built in)")
    simulate.add_argument("--distance", type=distance, help=(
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
    simulate.add_argument("--lcm", type=lcm_url, metavar="URL", help=(
        "run the cell split in two over LCM: the station (plant, sensors, judge) here and "
        "the catcher in a second process, in lockstep (memq://: both in this process); "
        "reports each throw's late 1 kHz ticks and frame traffic"))


def _html_paths(html: Path, seeds: list[int]) -> list[Path]:
    if len(seeds) == 1:
        return [html]
    return [html.with_name(f"{html.stem}_seed{seed}{html.suffix or '.html'}") for seed in seeds]


def _cm(value) -> str:
    return "  n/a  " if value is None else f"{100 * value:4.1f} cm"


def _ms(value) -> str:
    return "  n/a " if value is None else f"{1000 * value:4.0f} ms"


def _summary_line(index: int, total: int, record: dict) -> str:
    """One short line per throw: what happened, how close, how soon the arm got there."""
    line = (f"throw {index + 1}/{total}  seed {record['seed']:<6d} {record['distance_m']:.2f} m  "
            f"{record['outcome']:<11s} miss {_cm(record['miss_distance_m'])}  "
            f"goal at {_ms(record['time_to_goal_s'])}")
    if record["localizer"] != "none":
        line += f"  estimate off {_cm(record['final_intercept_error_m'])}"
    return line


def _detail_line(record: dict) -> str:
    """--verbose: the flight, the arm against Franka's limits, and what the sensors saw."""
    peak = max(record["peak_joint_speed_ratio_in_flight"])
    safety = (f"{record['safety_violation']} at {1000 * record['safety_violation_time_s']:.0f} "
              "ms" if record["safety_violation"] else "within limits")
    line = (f"    flight {_ms(record['time_of_flight_s']).strip()}; peak joint speed "
            f"{100 * peak:.0f} % of limit in flight, "
            f"{100 * max(record['peak_joint_speed_ratio']):.0f} % in all; peak external torque "
            f"{max(record['peak_external_torque_nm']):.0f} N m, force "
            f"{max(record['peak_external_wrench'][:3]):.0f} N; safety {safety}")
    if record["localizer"] != "none":
        line += (f"; detections camera {record['detections_camera']}, radar "
                 f"{record['detections_radar']}")
    return line


def run_simulate(args) -> int:
    """`simulate`: seeded throws through the cell; a line each (-v: two), or --json."""
    scenario = scenario_from(args.scenario)
    apply_pipeline_flags(scenario, args)
    if args.frames is not None:
        if resolve_localizer(scenario) != "colour":
            raise UsageError("--frames draws the colour filter's mask: use --localizer colour")
        check_writable_folder(args.frames, "--frames")
    if args.lcm:
        return run_simulate_over_lcm(scenario, args)
    first_seed = scenario.seed if args.seed is None else args.seed
    seeds = [first_seed + i for i in range(args.throws)]
    html_paths = _html_paths(args.html, seeds) if args.html else []
    for path in html_paths:
        check_writable_file(path, "--html")

    meshcat = Meshcat() if html_paths else None
    cell = build_cell(scenario, meshcat=meshcat, frames_dir=args.frames)
    distances = scenario.throw.distances_m
    records = []
    # Several throws: a progress bar on stderr (stdout stays the summary or the JSON).
    bar = tqdm(total=len(seeds), unit="throw", desc="simulate", file=sys.stderr,
               disable=len(seeds) < 2 or args.quiet, dynamic_ncols=True)
    for i, seed in enumerate(seeds):
        distance = args.distance if args.distance is not None else distances[seed % len(distances)]
        throw = cell.sample_throw(distance, seed)
        result = cell.simulate(throw, record=bool(html_paths))
        record = throw_record(throw, result, scenario)
        records.append(record)
        if html_paths:
            write_html_atomically(playback_page(meshcat.StaticHtml(), record), html_paths[i])
        if not (args.json or args.quiet):
            bar.write(_summary_line(i, len(seeds), record), file=sys.stdout)
            if args.verbose:
                bar.write(_detail_line(record), file=sys.stdout)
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
