"""The paper's lab (`examples/scenarios/paper_lab.yaml`): every key it sets away from the
default is a physical parameter cited in docs/sources.md, "The paper's lab"."""

import dataclasses
from pathlib import Path

import pytest

from drake_catch.scenario import Scenario, load_scenario

ROOT = Path(__file__).resolve().parents[1]
PAPER_LAB = ROOT / "examples" / "scenarios" / "paper_lab.yaml"
SECTION = "## The paper's lab"


def changed_keys(scenario, default, prefix: str = "") -> dict[str, object]:
    """Dotted keys whose values differ from the default's, with the scenario's values."""
    changed = {}
    for field in dataclasses.fields(default):
        mine, theirs = getattr(scenario, field.name), getattr(default, field.name)
        key = f"{prefix}{field.name}"
        if dataclasses.is_dataclass(theirs):
            changed.update(changed_keys(mine, theirs, f"{key}."))
        elif mine != theirs:
            changed[key] = mine
    return changed


def paper_lab_table() -> dict[str, str]:
    """The section's table: key -> its row."""
    text = (ROOT / "docs" / "sources.md").read_text()
    section = text[text.index(SECTION):]
    section = section[:section.index("\n## ", len(SECTION))]
    rows = {}
    for line in section.splitlines():
        if line.startswith("| `"):
            key = line.split("`")[1]
            rows[key] = line
    return rows


def test_every_key_the_paper_lab_changes_is_cited_with_its_value():
    changed = changed_keys(load_scenario(PAPER_LAB), Scenario())
    assert len(changed) >= 4  # the lab is not the default
    rows = paper_lab_table()
    assert sorted(changed) == sorted(rows)
    for key, value in changed.items():
        cited = rows[key].split("|")[2]
        if isinstance(value, bool):
            assert str(value).lower() in cited, (key, value, cited)
        elif isinstance(value, float):
            assert float(cited.strip().split()[0]) == pytest.approx(value), (key, cited)
        else:
            assert f"`{value}`" in cited, (key, value, cited)


def test_the_table_checks_catch_an_uncited_key():
    # Breaking it once: a key set in the lab but not in the table must show up.
    lab = load_scenario(PAPER_LAB)
    lab.radar.elevation_noise_deg = 3.2
    assert "radar.elevation_noise_deg" in set(changed_keys(lab, Scenario())) - set(
        paper_lab_table())
