"""What every subcommand shares: one-line errors, the scenario and pipeline options."""

from __future__ import annotations

import argparse
from pathlib import Path

from drake_catch.arguments import UsageError
from drake_catch.registry import LOCALIZERS, track_predictors
from drake_catch.scenario import (
    MAX_DISTANCE_M,
    MIN_DISTANCE_M,
    Scenario,
    ScenarioError,
    load_scenario,
    resolve_localizer,
    validate_distance,
)

EXIT_BAD_INPUT = 2
# An experiment some of whose throws raised: their error records are in its journal.
EXIT_THROW_ERRORS = 1


class MissingCommandError(UsageError):
    """A command (or `experiment`) given without its subcommand: its usage is the answer."""

    def __init__(self, parser: argparse.ArgumentParser) -> None:
        super().__init__(f"{parser.prog}: a command is needed")
        self.usage = parser.format_help()


class Parser(argparse.ArgumentParser):
    """argparse that reports errors in one line instead of usage plus error.

    A bare command (no subcommand) answers with its usage and the subcommands it has.
    Options are never abbreviated (`--throws` must not silently mean another option), and
    an option renamed in 0.14.0 gets its new name in the error.
    """

    RENAMED = {"--first-seed": "--seed",
               "--throws": "--throws-per-distance in experiment commands"}

    def __init__(self, *args, **kwargs) -> None:
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)

    def error(self, message: str) -> None:  # noqa: D102
        if message.startswith("unrecognized arguments: "):
            unknown = message.split(": ", 1)[1].split()
            hints = [f"{old} is now {new}" for old, new in self.RENAMED.items()
                     if old in unknown]
            if hints:
                message += f" ({'; '.join(hints)})"
        if message.startswith("the following arguments are required: ") and any(
                isinstance(action, argparse._SubParsersAction) and action.dest in message
                for action in self._actions):
            raise MissingCommandError(self)
        raise UsageError(message)


def distance(text: str) -> float:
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


def scenario_from(path: Path | None) -> Scenario:
    """The scenario file, or the built-in defaults."""
    return load_scenario(path) if path else Scenario()


def _one_of(names: tuple[str, ...]) -> str:
    """'a, b or c'."""
    return names[0] if len(names) == 1 else f"{', '.join(names[:-1])} or {names[-1]}"


def apply_pipeline_flags(scenario: Scenario, args) -> None:
    """--predictor and --localizer over the scenario, checked for consistency."""
    if args.predictor:
        scenario.predictor.name = args.predictor
    if args.localizer:
        scenario.perception.localizer = args.localizer
    if scenario.predictor.name in track_predictors() and resolve_localizer(scenario) == "none":
        raise UsageError(f"--predictor {scenario.predictor.name} needs a localiser: "
                         f"use --localizer {_one_of(LOCALIZERS.names())}")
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


