"""`drake-catch calibrate`: the sensors' poses against a surveyed target, as a lab does."""

from __future__ import annotations

import math
from pathlib import Path

from drake_catch.arguments import UsageError, check_writable_file, whole_number
from drake_catch.commands.parsing import scenario_from
from drake_catch.files import write_text_atomically
from drake_catch.hardware.realsense import RealSenseError
from drake_catch.lab.calibration import calibrate_camera, calibrate_radar
from drake_catch.lab.recordings import (
    calibrate_camera_from_recordings,
    calibrate_radar_from_log,
)
from drake_catch.scenario import dump_scenario


def add_command(commands) -> None:
    """Adds `calibrate` to the CLI's sub-parsers."""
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
    calibrate.add_argument("--recordings", type=Path, metavar="FOLDER", help=(
        "calibrate the camera from a lab's recordings instead: stations.csv (station, "
        "x_m, y_m, z_m: each surveyed point, paper frame) and one D435 recording "
        "<station>.db3 of Piglet on its stand per station; writes the pose found as "
        "camera.calibration_error against the scenario's mount"))
    calibrate.add_argument("--radar-log", type=Path, metavar="FILE", help=(
        "calibrate the radar against the camera from a lab's LCM log of throws (lcm-logger"
        " on `drake-catch sensors`' channels; needs the lcmlog extra), after --recordings "
        "if given; writes radar.calibration_error against the scenario's radar mount"))


def _pose_error_text(error) -> str:
    return (f"{math.hypot(*error.translation_m) * 100:.1f} cm, "
            f"{max(abs(v) for v in error.rotation_deg):.2f} deg")


def run_calibrate(args) -> int:
    scenario = scenario_from(args.scenario)
    check_writable_file(args.out, "--out")
    if args.recordings is not None or args.radar_log is not None:
        return _calibrate_from_lab(scenario, args)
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


def _calibrate_from_lab(scenario, args) -> int:
    """The camera from station recordings and the radar from a log of throws, as given."""
    if args.radar_throws:
        raise UsageError("--radar-throws with --recordings or --radar-log: a lab's "
                         "calibration reads its own throws (--radar-log), not simulated ones")
    sources = []
    if args.recordings is not None:
        try:
            camera = calibrate_camera_from_recordings(scenario, args.recordings)
        except RealSenseError as error:
            raise UsageError(f"--recordings {args.recordings}: {error}") from None
        scenario.camera.calibration_error = camera.residual_error
        print(f"camera: the pose that fits {camera.stations_used} stations is "
              f"{_pose_error_text(camera.residual_error)} (largest angle) from the "
              f"scenario's mount (fit residual {camera.rms_residual_m * 100:.1f} cm RMS)")
        sources.append(f"--recordings {args.recordings}")
    if args.radar_log is not None:
        radar = calibrate_radar_from_log(scenario, args.radar_log)
        scenario.radar.calibration_error = radar.residual_error
        print(f"radar: the pose that fits the camera over {radar.throws_used} throws "
              f"({radar.points_used} points) is {_pose_error_text(radar.residual_error)} "
              f"from the scenario's mount (fit residual {radar.rms_residual_m * 100:.1f} cm"
              " RMS)")
        sources.append(f"--radar-log {args.radar_log}")
    write_text_atomically(args.out, f"# calibration_error from `drake-catch calibrate "
                          f"{' '.join(sources)}`\n" + dump_scenario(scenario))
    print(f"wrote {args.out}")
    return 0
