"""Command-line argument types and checks shared by every `drake-catch` command."""

from __future__ import annotations

import argparse
import math
import os
from collections.abc import Callable
from pathlib import Path


class UsageError(Exception):
    """Bad input from the command line; the message is one line."""


def whole_number(minimum: int):
    """An argparse type: an integer of at least `minimum`."""
    expected = "a positive whole number" if minimum == 1 else f"a whole number >= {minimum}"

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"expected {expected}, got {value}")
        return value
    return parse


def finite_number(check: Callable[[float], bool], expected: str):
    """An argparse type: a finite number for which `check` holds (`expected` says which)."""
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
        if not (math.isfinite(value) and check(value)):
            raise argparse.ArgumentTypeError(f"expected {expected}, got {text}")
        return value
    return parse


positive_number = finite_number(lambda v: v > 0, "a positive number")
non_negative_number = finite_number(lambda v: v >= 0, "zero or a positive number")


def check_writable_folder(path: Path, flag: str) -> None:
    if path.exists() and not path.is_dir():
        raise UsageError(f"{flag} {path}: is a file, expected a folder")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise UsageError(f"{flag} {path}: cannot create the folder ({error.strerror})") from None
    if not os.access(path, os.W_OK):
        raise UsageError(f"{flag} {path}: not writable")


def check_writable_file(path: Path, flag: str) -> None:
    """UsageError unless `path` can be written as a file (its folder exists)."""
    if path.exists() and path.is_dir():
        raise UsageError(f"{flag} {path}: is a folder, expected a file path")
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise UsageError(f"{flag} {path}: folder {parent} does not exist")
    if not os.access(parent, os.W_OK) or (path.exists() and not os.access(path, os.W_OK)):
        raise UsageError(f"{flag} {path}: not writable")
