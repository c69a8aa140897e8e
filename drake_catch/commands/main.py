"""The `drake-catch` entry point: the parser of every subcommand, and the dispatch.

Bad input gets one line on stderr naming what was wrong and what is allowed, and exit
code 2; nothing is simulated before the input has been checked.
"""

from __future__ import annotations

import argparse
import logging
import os
import sys

from drake_catch import __version__
from drake_catch.arguments import UsageError
from drake_catch.commands import (
    calibrate,
    diagram,
    experiment,
    identify_flight,
    lcm_cell,
    learning,
    recorded,
)
from drake_catch.commands import simulate as simulate_command
from drake_catch.commands.parsing import EXIT_BAD_INPUT, MissingCommandError, Parser
from drake_catch.networks.errors import WeightsError
from drake_catch.scenario import ScenarioError


def make_parser() -> argparse.ArgumentParser:
    parser = Parser(prog="drake-catch", description=(
        "Simulate a Franka Panda catching a thrown Piglet (Catal et al.) in Drake."))
    parser.add_argument("--version", action="version", version=f"drake-catch {__version__}")
    parser.add_argument("-v", "--verbose", action="store_true", help=(
        "say more: simulate's details per throw, Drake's INFO messages (such as Meshcat's "
        "address); may come anywhere on the command line"))
    parser.add_argument("-q", "--quiet", action="store_true", help=(
        "say less: no progress bars, no per-throw lines; may come anywhere"))
    commands = parser.add_subparsers(dest="command", required=True, parser_class=Parser)

    simulate_command.add_commands(commands)
    diagram.add_command(commands)
    calibrate.add_command(commands)
    identify_flight.add_command(commands)
    learning.add_commands(commands)
    learning.add_evaluate_localizers_command(commands)
    experiment.add_commands(commands)
    recorded.add_command(commands)
    lcm_cell.add_commands(commands)
    lcm_cell.add_sensors_command(commands)
    return parser


GLOBAL_FLAGS = {"-v": "verbose", "--verbose": "verbose", "-q": "quiet", "--quiet": "quiet"}


def _global_flags(argv: list[str]) -> tuple[list[str], dict[str, bool]]:
    """--verbose and --quiet wherever they are, and the rest of the command line."""
    flags = {"verbose": False, "quiet": False}
    rest = []
    for arg in argv:
        if arg in GLOBAL_FLAGS:
            flags[GLOBAL_FLAGS[arg]] = True
        else:
            rest.append(arg)
    if flags["verbose"] and flags["quiet"]:
        raise UsageError("--verbose and --quiet: choose one")
    # Drake's INFO lines (Meshcat's address, ...) only when asked for.
    logging.getLogger("drake").setLevel(logging.INFO if flags["verbose"] else logging.WARNING)
    return rest, flags


def _runners() -> dict:
    """Each subcommand's run function: the parsed options in, an exit code out."""
    return {"simulate": simulate_command.run_simulate, "diagram": diagram.run_diagram,
            "calibrate": calibrate.run_calibrate,
            "identify-flight": identify_flight.run_identify_flight,
            "dataset": learning.run_dataset, "train": learning.run_train,
            "evaluate-localizers": learning.run_evaluate_localizers,
            "experiment": experiment.run_experiment, "report": experiment.run_report,
            "evaluate-predictors": recorded.run_evaluate_predictors,
            "station": lcm_cell.run_station, "catcher": lcm_cell.run_catcher,
            "sensors": lcm_cell.run_sensors}


def main(argv: list[str] | None = None) -> int:
    """Parses the command line and runs the subcommand; bad input: one line, exit 2."""
    try:
        rest, flags = _global_flags(sys.argv[1:] if argv is None else argv)
        args = make_parser().parse_args(rest)
        vars(args).update(flags)
        return _runners()[args.command](args)
    except MissingCommandError as missing:
        print(missing.usage, end="", file=sys.stderr)
        return EXIT_BAD_INPUT
    except (UsageError, ScenarioError, WeightsError) as error:
        print(f"drake-catch: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("drake-catch: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # `drake-catch ... | head` closed the pipe: stop quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141


if __name__ == "__main__":
    sys.exit(main())
