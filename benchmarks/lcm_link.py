"""The station and the catcher as two processes over LCM, against the one-diagram cell.

    python benchmarks/lcm_link.py [--throws 20] [--seed 100000] [--scenario FILE]
                                  [--lcm URL]

Runs each seeded throw twice: in one diagram (`build_cell`) and split, the station here
and `drake-catch catcher` in a second process on the LCM (UDP multicast on the loopback
interface by default), in lockstep. Prints, per throw and in all: whether the outcomes
agree and the miss distances' difference; the 1 kHz ticks whose round trip (status out,
the catcher's answer in, wall clock) took longer than a period, which a real driver
would have found late; the catcher's compute per tick; and the time from a camera
capture to the first command an estimate from it can shape (simulated time: the
scenario's latency model plus the control ticks), beside the paper's 128-176 ms.
Asserts nothing. The default scenario runs colour + EKF (the oracle reads the truth,
which a catcher cannot).
"""

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from pydrake.lcm import DrakeLcm

from drake_catch.cell import build_cell
from drake_catch.commands.lcm_cell import DEFAULT_LCM_URL, stop_catcher_process
from drake_catch.experiments.statistics import wilson_interval
from drake_catch.lcm_cell.link import StationLink
from drake_catch.lcm_cell.station import build_station
from drake_catch.scenario import Scenario, dump_scenario, load_scenario


def ms(values) -> str:
    values = 1e3 * np.asarray(values)
    return (f"median {np.median(values):.2f}, p99 {np.percentile(values, 99):.2f}, "
            f"max {values.max():.1f} ms")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--throws", type=int, default=20)
    parser.add_argument("--seed", type=int, default=100000,
                        help="first seed (default: the held-out block's first)")
    parser.add_argument("--scenario", type=Path)
    parser.add_argument("--lcm", default=DEFAULT_LCM_URL)
    args = parser.parse_args()
    scenario = load_scenario(args.scenario) if args.scenario else Scenario()
    if args.scenario is None:
        scenario.predictor.name = "ekf"
    seeds = range(args.seed, args.seed + args.throws)
    distances = scenario.throw.distances_m

    cell = build_cell(scenario)
    direct = {}
    started = time.perf_counter()
    for seed in seeds:
        direct[seed] = cell.simulate(cell.sample_throw(distances[seed % len(distances)], seed))
    direct_s = time.perf_counter() - started

    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "scenario.yaml"
        path.write_text(dump_scenario(scenario), encoding="utf-8")
        catcher = subprocess.Popen(
            [sys.executable, "-m", "drake_catch", "-q", "catcher", "--scenario", str(path),
             "--lcm", args.lcm, "--json", "--idle-timeout-s", "600"],
            stdout=subprocess.PIPE, text=True)
        link = StationLink(build_station(scenario), DrakeLcm(args.lcm),
                           catcher_alive=lambda: catcher.poll() is None)
        link.wait_for_catcher()
        split = {}
        started = time.perf_counter()
        for seed in seeds:
            split[seed] = link.run(link.station.sample_throw(distances[seed % len(distances)],
                                                             seed))
        split_s = time.perf_counter() - started
        output = stop_catcher_process(link, catcher)
    catcher_throws = {t["seed"]: t for t in map(json.loads, output.splitlines())}

    print(f"{scenario.perception.localizer} + {scenario.predictor.name}, seeds {seeds[0]}-"
          f"{seeds[-1]}, LCM {args.lcm}")
    print("seed    one diagram         over LCM            late/ticks  round trip med/max"
          "  catcher CPU med/p99  capture->command")
    trips, late, ticks, agree, differences, captures, over = [], 0, 0, 0, [], [], 0
    for seed in seeds:
        one, two, timing = direct[seed].outcome, split[seed], catcher_throws[seed]
        link_summary = two.link.summary()
        trips += two.link.round_trip_s
        late += link_summary["late_ticks"]
        ticks += link_summary["ticks"]
        over += timing["cpu_ticks_over_period"]
        agree += one.outcome == two.outcome.outcome
        differences.append(abs(one.miss_distance_m - two.outcome.miss_distance_m))
        captures += timing["capture_to_command_s"]
        print(f"{seed:<7d} {one.outcome:<8s}{100 * one.miss_distance_m:5.1f} cm    "
              f"{two.outcome.outcome:<8s}{100 * two.outcome.miss_distance_m:5.1f} cm    "
              f"{link_summary['late_ticks']:>5d}/{link_summary['ticks']:<5d} "
              f"{link_summary['round_trip_ms']['median']:6.2f}/"
              f"{link_summary['round_trip_ms']['max']:5.1f} ms   "
              f"{timing['tick_cpu_ms']['median']:5.2f}/{timing['tick_cpu_ms']['p99']:5.2f} ms    "
              f"{timing['capture_to_command_ms']['median']:5.0f} ms")
    caught_one = sum(direct[s].outcome.caught for s in seeds)
    caught_two = sum(split[s].outcome.caught for s in seeds)
    n = len(seeds)
    print(f"\noutcomes agree: {agree}/{n}; miss distance differs by median "
          f"{1e3 * np.median(differences):.2f} mm, max {1e3 * max(differences):.2f} mm")
    for label, caught in (("one diagram", caught_one), ("over LCM", caught_two)):
        low, high = wilson_interval(caught, n)
        print(f"caught, {label}: {caught}/{n} ({100 * low:.0f}-{100 * high:.0f} %)")
    print(f"late ticks (round trip over 1 ms): {late} of {ticks}; missed: "
          f"{sum(s.link.summary()['missed_ticks'] for s in split.values())}")
    print(f"round trip per tick: {ms(trips)}")
    print(f"catcher compute (its CPU time per tick) over 1 ms: {over} of {ticks} ticks")
    if captures:
        print(f"capture to command (simulated, {len(captures)} estimates): {ms(captures)};"
              " the paper: 128-176 ms")
    print(f"wall clock: one diagram {direct_s:.0f} s, over LCM {split_s:.0f} s "
          f"({split_s / direct_s:.1f}x)")


if __name__ == "__main__":
    main()
