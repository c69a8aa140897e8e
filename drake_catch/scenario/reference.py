"""The scenario reference page, made from the dataclasses themselves.

Every key of `Scenario` with its default, its unit (from the name's suffix, the project's
naming rule), what the validation accepts (the validation's own message for a value it
refuses) and the comment the source gives it (what it is and where it comes from).
`python -m drake_catch.scenario.reference docs/scenario-reference.md` writes the page;
a test checks that the committed page is the one these dataclasses make.
"""

from __future__ import annotations

import copy
import dataclasses
import inspect
import math
import re
import sys
from pathlib import Path

from drake_catch.files import write_text_atomically
from drake_catch.scenario.errors import ScenarioError
from drake_catch.scenario.schema import Scenario, validate_scenario

# A key's unit from its name's suffix, longest first (SI, the unit in the name).
UNIT_SUFFIXES = (("_n_s_per_m", "N s/m"), ("_n_per_m", "N/m"), ("_kg_m3", "kg/m^3"),
                 ("_rad_s", "rad/s"), ("_m_s2", "m/s^2"), ("_m_s", "m/s"), ("_per_m", "1/m"),
                 ("_m2", "m^2"), ("_deg", "deg"), ("_rad", "rad"), ("_hz", "Hz"),
                 ("_px", "px"), ("_ms", "ms"), ("_nm", "N m"), ("_kg", "kg"), ("_m", "m"),
                 ("_s", "s"), ("_n", "N"))
FIELD_LINE = re.compile(r"\s+\w+\s*:\s*[\w\[\]|. ]+=")
NOT_A_NAME = "__not_a_value__"
NOT_A_NUMBER = -1.0e9


@dataclasses.dataclass(frozen=True)
class KeyReference:
    key: str
    default: str
    unit: str
    accepted: str
    about: str


def split_unit(name: str) -> tuple[str, str]:
    """(the name without its unit suffix, the unit), or (name, '') where it states none."""
    for suffix, unit in UNIT_SUFFIXES:
        if name.endswith(suffix):
            return name[:-len(suffix)], unit
    return name, ""


def unit_of(name: str) -> str:
    """The unit a key's name states, or '' (counts, flags, names, ratios)."""
    return split_unit(name)[1]


def field_comment(cls: type, name: str) -> str:
    """The comment lines directly above a field in its class's source, joined."""
    lines = inspect.getsource(cls).splitlines()
    for index, line in enumerate(lines):
        if re.match(rf"\s+{re.escape(name)}\s*:", line):
            above = []
            for previous in reversed(lines[:index]):
                stripped = previous.strip()
                if stripped.startswith("#"):
                    above.insert(0, stripped.lstrip("#").strip())
                elif above or not FIELD_LINE.match(previous):
                    break  # a field just above without a comment of its own shares one
            return " ".join(above)
    return ""


def _yaml_value(value) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if dataclasses.is_dataclass(value):
        return "{" + ", ".join(f"{k}: {_yaml_value(v)}"
                               for k, v in dataclasses.asdict(value).items()) + "}"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {_yaml_value(v)}" for k, v in value.items()) + "}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_yaml_value(v) for v in value) + "]"
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


def _probe(value):
    """A value of the key's type that no sensible range holds, or None to not probe."""
    if isinstance(value, bool):
        return None
    if isinstance(value, (int, float)) or value is None:
        return NOT_A_NUMBER
    if isinstance(value, str):
        return NOT_A_NAME
    return None


def accepted_values(scenario: Scenario, path: list[str], value) -> str:
    """What the validation accepts for the key: its message for a value it refuses."""
    if isinstance(value, bool):
        return "true or false"
    probe = _probe(value)
    if probe is None:
        return ""
    trial = copy.deepcopy(scenario)
    owner = trial
    for part in path[:-1]:
        owner = getattr(owner, part)
    setattr(owner, path[-1], probe)
    key = ".".join(path)
    try:
        validate_scenario(trial, "scenario")
    except (ScenarioError, TypeError, ValueError) as error:
        found = re.search(rf"\b{re.escape(key)} = .*?, expected (.*)$", str(error))
        if found:
            return found.group(1)
    if isinstance(value, str):
        return "any name"
    return "any number" if not (isinstance(value, float) and math.isnan(value)) else ""


def key_references(scenario: Scenario | None = None) -> list[KeyReference]:
    """Every leaf key of the scenario, depth first, in the dataclasses' field order."""
    scenario = scenario or Scenario()
    found: list[KeyReference] = []

    def walk(node, path: list[str]) -> None:
        for item in dataclasses.fields(node):
            value = getattr(node, item.name)
            here = [*path, item.name]
            if dataclasses.is_dataclass(value):
                walk(value, here)
                continue
            found.append(KeyReference(
                key=".".join(here), default=_yaml_value(value), unit=unit_of(item.name),
                accepted=accepted_values(scenario, here, value),
                about=field_comment(type(node), item.name)))
    walk(scenario, [])
    return found


def _cell(text: str) -> str:
    return text.replace("|", "\\|") or "-"


def reference_page() -> str:
    """The Markdown page: one table per top-level section."""
    lines = ["# Scenario reference", "",
             "Every key a scenario file may set, made from the dataclasses in",
             "`drake_catch/scenario/` by `python -m drake_catch.scenario.reference "
             "docs/scenario-reference.md` (a test checks that this page is current).",
             "**Unit** is the one the key's name states (SI); **accepted** is what the "
             "scenario's validation accepts, in its own words (a value outside it is "
             "refused with a one-line error naming the file and the key); **what and "
             "whence** is the comment the source gives the key. Where each default comes "
             "from is listed in [Sources](sources.md); [Scenario files](scenario-files.md) "
             "shows a file.", ""]
    sections: dict[str, list[KeyReference]] = {}
    for reference in key_references():
        sections.setdefault(reference.key.split(".")[0], []).append(reference)
    for section, references in sections.items():
        lines += [f"## `{section}`", ""]
        doc = inspect.getdoc(type(getattr(Scenario(), section))) if "." in references[0].key \
            else ""
        if doc:
            lines += [doc.splitlines()[0], ""]
        lines += ["| key | default | unit | accepted | what and whence |",
                  "|---|---|---|---|---|"]
        lines += [f"| `{r.key}` | `{_cell(r.default)}` | {_cell(r.unit)} | {_cell(r.accepted)} "
                  f"| {_cell(r.about)} |" for r in references]
        lines.append("")
    return "\n".join(lines)


def main(argv: list[str]) -> int:
    if len(argv) != 1:
        print("usage: python -m drake_catch.scenario.reference docs/scenario-reference.md",
              file=sys.stderr)
        return 2
    write_text_atomically(Path(argv[0]), reference_page())
    print(f"{argv[0]}: {len(key_references())} keys")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
