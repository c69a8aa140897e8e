"""Reading a scenario from YAML and writing it back, with one-line errors.

Raw YAML is checked against the dataclass tree first (unknown keys, wrong types, each
named with its file and dotted key), then read with Drake's `yaml_load_typed` over the
defaults of the object it throws, then validated section by section.
"""

# No `from __future__ import annotations`: yaml_load_typed reads the field types.
import copy
import dataclasses
import functools
import typing
from pathlib import Path

import yaml
from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed

from drake_catch.scenario.errors import ScenarioError, first_line
from drake_catch.scenario.hardware import PandaGuardConfig
from drake_catch.scenario.schema import Scenario, apply_object, validate_scenario


def _object_in(raw, where: str) -> str:
    """The throw.object a YAML mapping names, or piglet."""
    throw = raw.get("throw") if isinstance(raw, dict) else None
    name = throw.get("object", "piglet") if isinstance(throw, dict) else "piglet"
    if not isinstance(name, str):
        raise ScenarioError(f"{where}: throw.object must be a string, got {name!r}")
    return name


def load_scenario(path: str | Path | None = None, *, yaml_text: str | None = None) -> Scenario:
    """Reads a scenario from a YAML file (or text), over the built-in defaults."""
    where = "scenario" if path is None else str(path)
    if path is not None:
        if Path(path).is_dir():
            raise ScenarioError(f"{path}: is a folder, expected a scenario YAML file")
        if not Path(path).is_file():
            raise ScenarioError(f"{path}: no such scenario file")
        try:
            yaml_text = Path(path).read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as error:
            raise ScenarioError(f"{path}: cannot read: {first_line(error)}") from None
    if yaml_text is None or not yaml_text.strip():
        scenario = Scenario()
    else:
        try:
            raw = yaml.safe_load(yaml_text)
        except yaml.YAMLError as error:
            detail = " ".join(str(error).split())
            raise ScenarioError(f"{where}: not valid YAML: {detail}") from None
        if raw is not None:
            check_schema(raw, Scenario, where, "")
        defaults = Scenario()
        apply_object(defaults, _object_in(raw, where), where)
        try:
            scenario = yaml_load_typed(schema=Scenario, data=yaml_text, defaults=defaults)
        except Exception as error:  # Anything check_schema did not foresee.
            raise ScenarioError(f"{where}: {first_line(error)}") from None
    validate_scenario(scenario, where)
    return scenario


_TYPE_NAMES = {float: "a number", int: "a whole number", str: "a string", bool: "true or false"}


def check_schema(raw, schema, where: str, prefix: str) -> None:
    """Checks raw YAML data against a dataclass schema, naming the first bad key."""
    label = prefix or "the top level"
    hints = typing.get_type_hints(schema)
    if not isinstance(raw, dict):
        raise ScenarioError(f"{where}: {label} must be a mapping with keys "
                            f"{', '.join(hints)}, got {raw!r}")
    for key, value in raw.items():
        name = f"{prefix}.{key}" if prefix else str(key)
        if key not in hints:
            raise ScenarioError(f"{where}: unknown key {name!r}; {label} takes "
                                f"{', '.join(hints)}")
        check_value(value, hints[key], where, name)


def check_value(value, expected, where: str, name: str) -> None:
    origin = typing.get_origin(expected)
    arguments = typing.get_args(expected)
    if type(None) in arguments:  # X | None: null, or a value of X
        if value is not None:
            (inner,) = (a for a in arguments if a is not type(None))
            check_value(value, inner, where, name)
        return
    if dataclasses.is_dataclass(expected):
        check_schema(value, expected, where, name)
    elif origin is list:
        (item_type,) = typing.get_args(expected)
        if not isinstance(value, list):
            raise ScenarioError(f"{where}: {name} = {value!r}, expected a list")
        for i, item in enumerate(value):
            check_value(item, item_type, where, f"{name}[{i}]")
    else:
        ok = {
            float: isinstance(value, (int, float)) and not isinstance(value, bool),
            int: isinstance(value, int) and not isinstance(value, bool),
            str: isinstance(value, str),
            bool: isinstance(value, bool),
        }[expected]
        if not ok:
            hint = ""
            if expected in (float, int) and isinstance(value, str) and _is_number(value):
                # YAML 1.1 reads 1e9 (no dot, no exponent sign) as a string.
                hint = (f" (YAML reads {value} as text: write it with a dot and a signed "
                        "exponent, such as 1.0e+9)")
            raise ScenarioError(
                f"{where}: {name} = {value!r}, expected {_TYPE_NAMES[expected]}{hint}")



def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def dump_scenario(scenario: Scenario) -> str:
    """The scenario as YAML, to echo it into results."""
    return yaml_dump_typed(scenario)


@functools.lru_cache(maxsize=64)
def _parsed(yaml_text: str) -> Scenario:
    return load_scenario(yaml_text=yaml_text)


def scenario_from_text(yaml_text: str) -> Scenario:
    """A stored scenario text (a manifest's, a job's) as a Scenario.

    Parsed and validated once per process and text; each call gets its own copy, which
    the caller may change (a pipeline, a swept parameter).
    """
    return copy.deepcopy(_parsed(yaml_text))


def load_guard_config(path: str | Path) -> PandaGuardConfig:
    """The Panda guard's settings from a YAML file (keys of PandaGuardConfig), checked."""
    where = str(path)
    if not Path(path).is_file():
        raise ScenarioError(f"{path}: no such guard file")
    try:
        text = Path(path).read_text(encoding="utf-8")
        raw = yaml.safe_load(text)
    except (OSError, UnicodeDecodeError) as error:
        raise ScenarioError(f"{path}: cannot read: {first_line(error)}") from None
    except yaml.YAMLError as error:
        raise ScenarioError(f"{where}: not valid YAML: {' '.join(str(error).split())}") from None
    if raw is None:
        config = PandaGuardConfig()
    else:
        check_schema(raw, PandaGuardConfig, where, "")
        config = yaml_load_typed(schema=PandaGuardConfig, data=text)
    config.validate(where, key="")
    return config
