"""The scenario's one error type and the checks every section's validation uses."""

from __future__ import annotations

import math


class ScenarioError(ValueError):
    """A scenario file or value that cannot be used; the message is one line."""


def first_line(error: Exception) -> str:
    """An exception's first line of text, or its type's name."""
    text = str(error).strip().splitlines()
    return text[0] if text else type(error).__name__


def require(condition: bool, where: str, key: str, expected: str, value) -> None:
    """Raises ScenarioError naming the file, the key, the value and what was expected."""
    if not condition:
        raise ScenarioError(f"{where}: {key} = {value!r}, expected {expected}")


def require_choice(value, choices: tuple[str, ...], where: str, key: str) -> None:
    """Raises ScenarioError unless `value` is one of `choices`."""
    require(value in choices, where, key, f"one of {', '.join(choices)}", value)


def require_positive(values: dict[str, float], where: str) -> None:
    """Each value finite and greater than 0."""
    for key, value in values.items():
        require(math.isfinite(value) and value > 0, where, key, "a positive number", value)


def require_non_negative(values: dict[str, float], where: str) -> None:
    """Each value finite and at least 0."""
    for key, value in values.items():
        require(math.isfinite(value) and value >= 0, where, key, "a number >= 0", value)
