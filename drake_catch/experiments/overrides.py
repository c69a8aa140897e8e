"""Scenario parameters by name: any dotted scenario key, and the named sweeps.

`set_parameter(scenario, "camera.exposure_s", 0.02)` sets one key, checked against the
scenario's types and ranges like a YAML file would be; `throw.object` also sets the
object's drag, colour range and size, as in a scenario file. The named parameters below are
the physical knobs an experiment sweeps; each says which keys it sets.
"""

from __future__ import annotations

import copy
import dataclasses
import typing
from collections.abc import Callable
from dataclasses import dataclass

import yaml

from drake_catch.scenario import (
    Scenario,
    ScenarioError,
    apply_object,
    check_value,
    validate_scenario,
)


@dataclass(frozen=True)
class NamedParameter:
    """A sweepable knob: what it means, its unit, and how it sets the scenario."""

    description: str
    unit: str
    apply: Callable[[Scenario, float], None]
    default: Callable[[Scenario], float]


def _latency(s: Scenario, value: float) -> None:
    s.predictor.latency.preset = "fixed"
    s.predictor.latency.fixed_s = value


def _scale_calibration(s: Scenario, value: float) -> None:
    defaults = Scenario()
    for ours, theirs in ((s.camera, defaults.camera), (s.radar, defaults.radar)):
        ours.calibration_error.translation_m = [
            value * v for v in theirs.calibration_error.translation_m]
        ours.calibration_error.rotation_deg = [
            value * v for v in theirs.calibration_error.rotation_deg]


def _depth_noise_scale(s: Scenario, value: float) -> None:
    s.camera.depth_subpixel = value * Scenario().camera.depth_subpixel


def _distance(s: Scenario, value: float) -> None:
    s.throw.distances_m = [value]


NAMED_PARAMETERS: dict[str, NamedParameter] = {
    "latency_s": NamedParameter(
        "processing latency from sensor input to a published point (fixed preset)", "s",
        _latency, lambda s: s.predictor.latency.fixed_s),
    "depth_noise_scale": NamedParameter(
        "D435 depth noise relative to the datasheet model (camera.depth_subpixel / 0.08)",
        "x", _depth_noise_scale, lambda s: s.camera.depth_subpixel / 0.08),
    "calibration_error_scale": NamedParameter(
        "camera and radar calibration errors relative to the defaults", "x",
        _scale_calibration, lambda s: 1.0),
    "exposure_s": NamedParameter(
        "colour exposure, the length of the motion blur (camera.exposure_s)", "s",
        lambda s, v: setattr(s.camera, "exposure_s", v), lambda s: s.camera.exposure_s),
    "radar_detection_probability": NamedParameter(
        "the radar's highest probability of detecting Piglet in a frame", "",
        lambda s, v: setattr(s.radar, "max_detection_probability", v),
        lambda s: s.radar.max_detection_probability),
    "distance_m": NamedParameter(
        "throwing distance, release point to interception plane", "m", _distance,
        lambda s: s.throw.distances_m[0]),
    "drag_coefficient": NamedParameter(
        "Piglet's drag coefficient (aerodynamics.drag_coefficient)", "",
        lambda s, v: setattr(s.aerodynamics, "drag_coefficient", v),
        lambda s: s.aerodynamics.drag_coefficient),
}


def parse_value(text: str):
    """A command-line value as YAML would read it (number, bool, list, string)."""
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError:
        return text


def _field_type(node, key: str, dotted: str):
    hints = typing.get_type_hints(type(node))
    if key not in hints:
        raise ScenarioError(f"unknown parameter {dotted!r}: {type(node).__name__} takes "
                            f"{', '.join(hints)}")
    return hints[key]


def check_parameter_name(name: str) -> None:
    """Raises ScenarioError unless `name` is a named parameter or a dotted scenario key."""
    if name in NAMED_PARAMETERS:
        return
    node = Scenario()
    parts = name.split(".")
    for i, part in enumerate(parts):
        expected = _field_type(node, part, name)
        if i < len(parts) - 1:
            if not dataclasses.is_dataclass(expected):
                raise ScenarioError(f"unknown parameter {name!r}: {'.'.join(parts[:i + 1])} "
                                    "has no sub-keys")
            node = getattr(node, part)
        elif dataclasses.is_dataclass(expected):
            raise ScenarioError(f"parameter {name!r} is a section; name one of its keys: "
                                f"{', '.join(typing.get_type_hints(expected))}")


def set_parameter(scenario: Scenario, name: str, value) -> Scenario:
    """A copy of the scenario with one parameter set, validated; ScenarioError if not."""
    check_parameter_name(name)
    result = copy.deepcopy(scenario)
    where = f"--param {name}"
    if name in NAMED_PARAMETERS:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ScenarioError(f"{where}: value {value!r}, expected a number")
        NAMED_PARAMETERS[name].apply(result, float(value))
    else:
        parts = name.split(".")
        node = result
        for part in parts[:-1]:
            node = getattr(node, part)
        expected = _field_type(node, parts[-1], name)
        if expected is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        check_value(value, expected, where, name)
        if name == "throw.object":
            apply_object(result, value, where)  # with its drag, colour range and size
        else:
            setattr(node, parts[-1], value)
    validate_scenario(result, where)
    return result
