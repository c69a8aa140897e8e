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
    cited = []
    for path in [*ROOT.glob("drake_catch/**/*.py"), *ROOT.glob("tests/*.py"),
                 ROOT / "README.md"]:
        text = path.read_text()
        assert "FACTS" + ".md" not in text, path  # the founding notes, outside the repository
        cited += re.findall(r"docs/sources\.md", text)
    assert cited
