"""`drake-catch identify-flight`: measure the toy's flight model from throws, for the EKF.

Simulates throws through the scenario's sensors (colour filter and radar, as a lab
records its throws), or reads a lab's recorded throws (`--recordings`), identifies the
drag and the process noise from their tracks (lab/flight_identification.py) and writes
the scenario with the EKF set to them.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from drake_catch.arguments import UsageError, check_writable_file, whole_number
from drake_catch.commands.parsing import scenario_from
from drake_catch.files import write_text_atomically
from drake_catch.hardware.realsense import RealSenseError
from drake_catch.lab.calibration import calibration_tracks
from drake_catch.lab.crossing_prior import measure_crossing_prior
from drake_catch.lab.flight_identification import identify_flight, on_grid_edge
from drake_catch.lab.recordings import recorded_tracks
from drake_catch.scenario import dump_scenario
from drake_catch.world.aerodynamics import nominal_drag_per_m

DEFAULT_THROWS = 40
DEFAULT_SEED = 1000  # the tuning block


def add_command(commands) -> None:
    command = commands.add_parser("identify-flight", help=(
        "identify the thrown object's drag and process noise from simulated throws, "
        "through the sensors; write the scenario with the EKF set to them"),
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    command.add_argument("--scenario", type=Path, help="scenario YAML (defaults built in)")
    command.add_argument("--out", type=Path, required=True,
                         help="the scenario YAML to write")
    command.add_argument("--throws", type=whole_number(3), default=DEFAULT_THROWS,
                         help="throws to identify from (distances in turn)")
    command.add_argument("--seed", type=whole_number(0), default=DEFAULT_SEED,
                         help="first throw's seed (SEED, SEED+1, ...: keep them out of the "
                         "held-out block)")
    command.add_argument("--recordings", type=Path, metavar="FOLDER", help=(
        "identify from a lab's recorded throws instead: one librealsense recording "
        "(*.db3, a D435's colour and depth) per throw, through the colour filter "
        "(--throws and --seed are then unused)"))
    command.add_argument("--crossing-prior", action="store_true", help=(
        "also measure where the throws cross the plane (each track's whole-track EKF "
        "estimate, pooled) and set the EKF's crossing prior to it"))


def run_identify_flight(args) -> int:
    scenario = scenario_from(args.scenario)
    check_writable_file(args.out, "--out")

    if args.recordings is not None:
        try:
            tracks = recorded_tracks(scenario, args.recordings)
        except RealSenseError as error:
            raise UsageError(f"--recordings {args.recordings}: {error}") from None
        nominal, args.throws = nominal_drag_per_m(scenario), len(tracks)
        source = f"--recordings {args.recordings}"
    else:
        tracks, nominal = calibration_tracks(scenario, args.throws, args.seed)
        source = f"--throws {args.throws} --seed {args.seed}"
    try:
        result = identify_flight(tracks, scenario.predictor.ekf, nominal)
    except ValueError as error:
        raise UsageError(f"identify-flight: {error}") from None
    drag = result.drag
    print(f"drag: k = {drag.drag_per_m:.4f} 1/m +- {drag.standard_error_per_m:.4f} (the "
          f"object's nominal {nominal:.4f}) from {drag.throws} of {args.throws} throws; "
          f"spread of the throws' own fits {drag.between_throws_std_per_m:.4f}")
    print(f"most likely EKF: drag prior 1-sigma {100 * result.drag_prior_relative_std:.0f} %, "
          f"white-noise acceleration {result.process_acceleration_psd:g} m/s^2/sqrt(Hz), "
          f"drag random walk {result.drag_random_walk:g} 1/m/sqrt(s)")
    for name in on_grid_edge(result):
        print(f"note: {name} = {getattr(result, name):g} is at an end of the searched grid; "
              "its most likely value may lie beyond it")
    scenario.predictor.ekf = result.apply(scenario.predictor.ekf)
    flags = ""
    if args.crossing_prior:
        try:
            prior = measure_crossing_prior(tracks, scenario.predictor.ekf, nominal,
                                           scenario.predictor.min_points)
        except ValueError as error:
            raise UsageError(f"identify-flight --crossing-prior: {error}") from None
        print(f"crossing prior: mean X, Y = {prior.mean_xy_m[0]:.3f}, {prior.mean_xy_m[1]:.3f} "
              f"m, 1-sigma {100 * prior.std_xy_m[0]:.1f}, {100 * prior.std_xy_m[1]:.1f} cm, "
              f"from {prior.throws} of {args.throws} throws")
        scenario.predictor.ekf = prior.apply(scenario.predictor.ekf)
        flags = " --crossing-prior"
    header = f"# predictor.ekf from `drake-catch identify-flight {source}{flags}`\n"
    write_text_atomically(args.out, header + dump_scenario(scenario))
    print(f"wrote {args.out}")
    return 0
