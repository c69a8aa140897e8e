"""`drake-catch station`, `drake-catch catcher` and `simulate --lcm`: the cell over LCM.

The station simulates the hardware and judges; the catcher is what a lab runs on its
computer. Both read the same scenario file; they meet on an LCM URL (UDP multicast on
the loopback interface by default; `memq://` only within one process).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from pydrake.lcm import DrakeLcm

from drake_catch.arguments import UsageError, positive_number, whole_number
from drake_catch.commands.parsing import distance, scenario_from
from drake_catch.hardware import iwr1443
from drake_catch.hardware.iwr1443 import RadarSourceError
from drake_catch.hardware.realsense import RealSenseError, RealSenseReader
from drake_catch.hardware.sensor_bridge import bridge
from drake_catch.lcm_cell.catcher import build_catcher, check_catcher_scenario
from drake_catch.lcm_cell.link import CatcherLink, LinkError, StationLink, StationThrow
from drake_catch.lcm_cell.station import build_station
from drake_catch.scenario import PandaGuardConfig, Scenario, dump_scenario, load_guard_config

# Drake's default LCM URL, with a receive buffer that holds a camera frame (about 0.3 MB
# compressed; the kernel's default buffer drops it). The kernel caps it at
# net.core.rmem_max.
DEFAULT_LCM_URL = "udpm://239.241.129.92:20185?ttl=0&recv_buf_size=4194304"
EXIT_LINK_FAILED = 1


def lcm_url(text: str) -> str:
    """An argparse type: an LCM URL drake-catch can use (udpm:// or memq://)."""
    if not text.startswith(("udpm://", "memq://")):
        raise argparse.ArgumentTypeError(
            f"expected an LCM URL udpm://GROUP:PORT?ttl=0 or memq://, got {text!r}")
    return text


def _open_lcm(url: str, flag: str = "--lcm") -> DrakeLcm:
    try:
        return DrakeLcm(url)
    except RuntimeError as error:
        raise UsageError(f"{flag} {url}: LCM cannot open it ({' '.join(str(error).split())})"
                         ) from None


def _two_process_url(url: str, command: str) -> str:
    if url.startswith("memq://"):
        raise UsageError(f"{command} --lcm memq://: an in-memory LCM reaches only its own "
                         "process; use udpm:// (or simulate --lcm memq:// for one process)")
    return url


def _add_scenario_and_lcm(parser, scenario_help: str) -> None:
    """The two options every LCM command takes: the scenario both ends read, the URL."""
    parser.add_argument("--scenario", type=Path, help=scenario_help)
    parser.add_argument("--lcm", type=lcm_url, default=DEFAULT_LCM_URL,
                        help=f"LCM URL (default {DEFAULT_LCM_URL})")


def add_commands(commands) -> None:
    """Adds `station` and `catcher` to the CLI's sub-parsers."""
    station = commands.add_parser("station", help=(
        "simulate the cell's hardware (plant, sensors, simulated Panda driver, judge) and "
        "throw, in lockstep with a `drake-catch catcher` on the same LCM"))
    _add_scenario_and_lcm(station, "scenario YAML (defaults built in); the catcher must "
                          "read the same one")
    station.add_argument("--throws", type=whole_number(1), default=1, help="throws (default 1)")
    station.add_argument("--seed", type=whole_number(0), help=(
        "seed of the first throw; throw i uses seed + i (default: the scenario's)"))
    station.add_argument("--distance", type=distance, help=(
        "throwing distance in metres (default: the scenario's, in turn)"))
    station.add_argument("--answer-timeout-s", type=positive_number, default=120.0, help=(
        "how long to wait for the catcher, to start and on every tick (default 120)"))
    station.add_argument("--json", action="store_true", help="print one JSON object")

    catcher = commands.add_parser("catcher", help=(
        "run the catcher (localisers, predictor, velocity controller, diff IK, the Panda "
        "guard) on an LCM: the simulated station's, or a real cell's"))
    _add_scenario_and_lcm(catcher, "scenario YAML (defaults built in)")
    catcher.add_argument("--guard", type=Path, help=(
        "the Panda guard's settings, YAML: status_timeout_s, dry_run, limit_fraction "
        "(default: Franka's limits, 5 ms timeout, commands sent)"))
    catcher.add_argument("--dry-run", action="store_true", help=(
        "compute every command and send none (over the guard file's dry_run)"))
    catcher.add_argument("--throws", type=whole_number(1), help=(
        "stop after this many throws (default: when the station says stop)"))
    catcher.add_argument("--idle-timeout-s", type=positive_number, help=(
        "give up after this long without a message (default: wait for ever)"))
    catcher.add_argument("--realtime", type=positive_number, metavar="SECONDS", help=(
        "drive a real cell (drake-franka-driver's PANDA_STATUS, the sensors' streams) for "
        "this long: clocked by the newest status, stopped by the guard when none comes"))
    catcher.add_argument("--seed", type=whole_number(0), default=0, help=(
        "with --realtime: the seed of the catcher's own random draws (default 0)"))
    catcher.add_argument("--json", action="store_true",
                         help="print one JSON line per throw: its ticks' timing")


def add_sensors_command(commands) -> None:
    """Adds `sensors`: a lab's D435 and IWR1443 (live or recorded) onto the LCM."""
    sensors = commands.add_parser("sensors", help=(
        "publish a D435 and an IWR1443, live or from recordings, on the catcher's LCM "
        "channels (needs the realsense / radar extras)"))
    _add_scenario_and_lcm(sensors, "scenario YAML: the camera's and the radar's settings "
                          "(defaults built in)")
    sensors.add_argument("--camera", metavar="live|FILE.db3", help=(
        "the D435: 'live', or a librealsense recording"))
    sensors.add_argument("--radar", metavar="PORT|FILE.mmw", help=(
        "the IWR1443's data UART (a device path or a pyserial URL), or a recorded byte "
        "stream (.mmw)"))
    sensors.add_argument("--time-offset-s", type=float, default=0.0, help=(
        "added to every stamp, to put the sensors in the driver's clock (default 0)"))


def _sensor_sources(scenario: Scenario, args) -> dict:
    sources = {}
    if args.camera is not None:
        path = None if args.camera == "live" else Path(args.camera)
        if path is not None and not path.is_file():
            raise UsageError(f"--camera {args.camera}: no such recording (or 'live')")
        # A live D435 stamps in librealsense's global time, the host's clock.
        sources["camera"] = lambda: RealSenseReader(scenario.camera, path, 0.0).frames()
    if args.radar is not None:
        if args.radar.endswith(".mmw"):
            if not Path(args.radar).is_file():
                raise UsageError(f"--radar {args.radar}: no such recording")
            sources["radar"] = lambda: iwr1443.recorded_frames(Path(args.radar),
                                                               scenario.radar)
        else:
            sources["radar"] = lambda: iwr1443.serial_frames(args.radar, scenario.radar,
                                                             clock=time.time)
    if not sources:
        raise UsageError("sensors: give --camera, --radar or both")
    return sources


def run_sensors(args) -> int:
    """`sensors`: publishes until every source ends (a recording) or Ctrl-C (live)."""
    scenario = scenario_from(args.scenario)
    sources = _sensor_sources(scenario, args)
    lcm = _open_lcm(args.lcm)
    try:
        counts = bridge(lcm, sources, args.time_offset_s)
    except (RealSenseError, RadarSourceError) as error:
        print(f"drake-catch: error: {' '.join(str(error).split())}", file=sys.stderr)
        return EXIT_LINK_FAILED
    if not args.quiet:
        print(", ".join(f"{name}: {count} frames" for name, count in counts.items()))
    return 0


def guard_config(args) -> PandaGuardConfig:
    config = load_guard_config(args.guard) if args.guard is not None else PandaGuardConfig()
    if args.dry_run:
        config.dry_run = True
    return config


def run_catcher(args) -> int:
    """`catcher`: serves throws until the station says stop (or --throws are done)."""
    url = _two_process_url(args.lcm, "catcher")
    scenario = scenario_from(args.scenario)
    config = guard_config(args)
    lcm = _open_lcm(url)
    link = CatcherLink(build_catcher(scenario, config, lcm), lcm)
    if args.realtime is not None:
        summary = link.serve_realtime(args.seed, args.realtime)
        _print_catcher_throw(summary, args)
        return 0
    try:
        link.serve(throws=args.throws, idle_timeout_s=args.idle_timeout_s,
                   on_throw=lambda summary: _print_catcher_throw(summary, args))
    except LinkError as error:
        print(f"drake-catch: error: {error}", file=sys.stderr)
        return EXIT_LINK_FAILED
    return 0


def _print_catcher_throw(summary: dict, args) -> None:
    if args.json:
        print(json.dumps(summary), flush=True)
    elif not args.quiet:
        print(f"seed {summary['seed']}: {summary['ticks']} ticks, "
              f"{summary['cpu_ticks_over_period']} computed in over 1 ms (median "
              f"{summary['tick_cpu_ms']['median']:.1f} ms CPU), capture to command median "
              f"{summary['capture_to_command_ms']['median']:.0f} ms", flush=True)


def run_station(args) -> int:
    """`station`: waits for a catcher, throws, judges; one line per throw, or --json."""
    url = _two_process_url(args.lcm, "station")
    scenario = scenario_from(args.scenario)
    lcm = _open_lcm(url)
    link = StationLink(build_station(scenario), lcm, answer_timeout_s=args.answer_timeout_s)
    try:
        results = run_throws(link, scenario, args.seed, args.throws, args.distance, args)
    except LinkError as error:
        print(f"drake-catch: error: {error} (is `drake-catch catcher --lcm {url}` running?"
              " Without a multicast route: sudo ip route add 224.0.0.0/4 dev lo)",
              file=sys.stderr)
        return EXIT_LINK_FAILED
    _print_results(results, args)
    return 0


def run_throws(link: StationLink, scenario: Scenario, first_seed: int | None, throws: int,
               fixed_distance_m: float | None, args, catcher_elsewhere: bool = True
               ) -> list[tuple[int, float, StationThrow]]:
    """Seeded throws through the link, the catcher stopped at the end.

    A catcher elsewhere (another process) is waited for; one in this process is ready.
    """
    first = scenario.seed if first_seed is None else first_seed
    distances = scenario.throw.distances_m
    if catcher_elsewhere:
        link.wait_for_catcher()
    results = []
    try:
        for i in range(throws):
            seed = first + i
            distance_m = (fixed_distance_m if fixed_distance_m is not None
                          else distances[seed % len(distances)])
            result = link.run(link.station.sample_throw(distance_m, seed))
            results.append((seed, distance_m, result))
            if not (args.json or args.quiet):
                print(throw_line(i, throws, seed, distance_m, result), flush=True)
    finally:
        link.stop_catcher()
    return results


def throw_line(index: int, total: int, seed: int, distance_m: float,
               result: StationThrow) -> str:
    link = result.link.summary()
    outcome = result.outcome
    return (f"throw {index + 1}/{total}  seed {seed:<6d} {distance_m:.2f} m  "
            f"{outcome.outcome:<11s} miss {100 * outcome.miss_distance_m:4.1f} cm  link: "
            f"{link['ticks']} ticks, {link['late_ticks']} late (round trip median "
            f"{link['round_trip_ms']['median']:.1f} ms, max {link['round_trip_ms']['max']:.0f}"
            f" ms), {link['frames_sent']} frames, {link['frame_megabytes']:.0f} MB")


def result_json(seed: int, distance_m: float, result: StationThrow) -> dict:
    outcome = result.outcome
    return {"seed": seed, "distance_m": distance_m, "caught": outcome.caught,
            "outcome": outcome.outcome, "miss_distance_m": outcome.miss_distance_m,
            "link": result.link.summary()}


def _print_results(results, args, catcher_throws: list[dict] | None = None) -> None:
    caught = sum(result.outcome.caught for _, _, result in results)
    if args.json:
        payload = {"catch_rate": caught / len(results),
                   "throws": [result_json(*r) for r in results]}
        if catcher_throws is not None:
            payload["catcher"] = catcher_throws
        print(json.dumps(payload))
        return
    print(f"catch rate: {caught}/{len(results)} ({100 * caught / len(results):.0f} %)")
    if catcher_throws:
        ticks = sum(t["ticks"] for t in catcher_throws)
        over = sum(t["cpu_ticks_over_period"] for t in catcher_throws)
        print(f"catcher: {over} of {ticks} ticks took over 1 ms of CPU to compute")


def run_simulate_over_lcm(scenario: Scenario, args) -> int:
    """`simulate --lcm`: the station here and a catcher in a second process (memq: here)."""
    if args.html or args.frames:
        raise UsageError("simulate --lcm judges at the station: --html and --frames need "
                         "the in-process cell (leave out --lcm)")
    check_catcher_scenario(scenario)
    url = args.lcm
    lcm = _open_lcm(url)
    if url.startswith("memq://"):
        station = StationLink(build_station(scenario), lcm)
        catcher = CatcherLink(build_catcher(scenario, PandaGuardConfig(), lcm), lcm)
        try:
            results = run_throws(station, scenario, args.seed, args.throws, args.distance, args,
                                 catcher_elsewhere=False)
        except LinkError as error:
            print(f"drake-catch: error: {error}", file=sys.stderr)
            return EXIT_LINK_FAILED
        lcm.HandleSubscriptions(0)  # the last throw's end, to the catcher
        _print_results(results, args, catcher.throws)
        return 0
    with tempfile.TemporaryDirectory(prefix="drake_catch_lcm_") as folder:
        scenario_path = Path(folder) / "scenario.yaml"
        scenario_path.write_text(dump_scenario(scenario), encoding="utf-8")
        child = subprocess.Popen(
            [sys.executable, "-m", "drake_catch", "-q", "catcher", "--scenario",
             str(scenario_path), "--lcm", url, "--json", "--idle-timeout-s", "300",
             "--throws", str(args.throws)],
            stdout=subprocess.PIPE, text=True)
        station = StationLink(build_station(scenario), lcm,
                              catcher_alive=lambda: child.poll() is None)
        try:
            results = run_throws(station, scenario, args.seed, args.throws, args.distance, args)
        except LinkError as error:
            child.kill()
            child.wait()
            print(f"drake-catch: error: {error} (without a multicast route: sudo ip route"
                  " add 224.0.0.0/4 dev lo, or --lcm memq:// for one process)",
                  file=sys.stderr)
            return EXIT_LINK_FAILED
        output = stop_catcher_process(station, child)
    catcher_throws = [json.loads(line) for line in output.splitlines() if line.strip()]
    _print_results(results, args, catcher_throws)
    return 0 if child.returncode == 0 else EXIT_LINK_FAILED


def stop_catcher_process(link: StationLink, child: subprocess.Popen,
                         timeout_s: float = 60.0) -> str:
    """Tells a catcher process to stop until it does (UDP may lose one message); its stdout.

    A catcher that has not ended within `timeout_s` is killed, and said so on stderr.
    """
    deadline = time.monotonic() + timeout_s
    while True:
        link.stop_catcher()
        try:
            output, _ = child.communicate(timeout=0.5)
            return output or ""
        except subprocess.TimeoutExpired:
            if time.monotonic() > deadline:
                child.kill()
                output, _ = child.communicate()
                print(f"drake-catch: the catcher process did not stop within {timeout_s:g} s"
                      " and was killed", file=sys.stderr)
                return output or ""
