"""docs/sources.md, the project's sources document: every scenario key it names exists,
and every source the code and the tests cite is that document."""

import dataclasses
import re
from pathlib import Path

from drake_catch.scenario import Scenario

ROOT = Path(__file__).resolve().parents[1]
SOURCES = ROOT / "docs" / "sources.md"


def _has_key(scenario: Scenario, dotted: str) -> bool:
    value = scenario
    for part in dotted.split("."):
        if not hasattr(value, part):
            return False
        value = getattr(value, part)
    return True


def test_every_scenario_key_in_the_sources_exists():
    text = SOURCES.read_text()
    sections = {field.name for field in dataclasses.fields(Scenario)}
    keys = [k for k in re.findall(r"`([a-z_]+(?:\.[a-z_0-9]+)+)`", text)
            if k.split(".")[0] in sections]
    assert len(keys) > 20
    missing = [k for k in keys if not _has_key(Scenario(), k)]
    assert not missing


def test_code_and_tests_cite_the_projects_own_sources():
    cited = {}
    for path in [*ROOT.glob("drake_catch/**/*.py"), *ROOT.glob("tests/*.py"),
                 ROOT / "README.md"]:
        text = path.read_text()
        assert "FACTS" + ".md" not in text, path  # the founding notes, outside the repository
        cited[path.relative_to(ROOT)] = len(re.findall(r"docs/sources\.md", text))
    # The models of the world and the sensors each name where their numbers come from.
    for module in ("frames.py", "world/aerodynamics.py", "world/plush_contact.py",
                   "world/foam_pad.py", "sensors/camera_model.py", "sensors/radar.py",
                   "scenario/sensors.py", "scenario/throw.py", "scenario/robot.py",
                   "scenario/control.py", "scenario/prediction.py", "scenario/judge.py",
                   "scenario/objects.py"):
        assert cited.get(Path("drake_catch") / module), module


def _rows_and_headings(text: str) -> tuple[list[str], list[str]]:
    """Each table row's first cell and each heading of the sources document."""
    rows = [line.strip("|").split("|")[0].strip() for line in text.splitlines()
            if line.startswith("| ") and not line.startswith("|---")]
    headings = [line.lstrip("#").strip() for line in text.splitlines() if line.startswith("#")]
    return rows, headings


def test_a_quoted_citation_names_a_row_or_a_heading_of_the_sources():
    rows, headings = _rows_and_headings(SOURCES.read_text())
    quoted = []
    for path in [*ROOT.glob("drake_catch/**/*.py"), *ROOT.glob("tests/*.py")]:
        quoted += [(path.name, name) for name in
                   re.findall(r'docs/sources\.md,? "([^"]+)"', path.read_text())]
    assert quoted
    unknown = [(path, name) for path, name in quoted
               if not any(entry.startswith(name) for entry in rows + headings)]
    assert not unknown


def _used_in_entries(text: str) -> list[str]:
    """The backticked names in the sources' "used in" column that name a file."""
    entries = []
    for line in text.splitlines():
        if line.startswith("| ") and not line.startswith(("|---", "| what")):
            used_in = line.strip().strip("|").split("|")[-1]
            entries += [name for name in re.findall(r"`([^`]+)`", used_in)
                        if "/" in name or re.search(r"\.(py|sdf|urdf|yaml|md)$", name)]
    return entries


def test_every_file_the_sources_say_a_number_is_used_in_exists():
    missing = []
    entries = _used_in_entries(SOURCES.read_text())
    assert len(entries) > 50
    for name in entries:
        path, _, attribute = name.partition(".") if not re.search(
            r"\.(py|sdf|urdf|yaml|md)$", name) else (name, "", "")
        if attribute:  # module.NAME, the module's path without .py
            module = ROOT / "drake_catch" / f"{path}.py"
            if not module.exists() or not re.search(
                    rf"^(class |def )?{attribute.split('.')[0]}\b", module.read_text(), re.M):
                missing.append(name)
        elif not any((base / path).exists() for base in (ROOT, ROOT / "drake_catch")):
            missing.append(name)
    assert not missing
