"""The paper's labs (`examples/scenarios/paper_lab.yaml` and its bottom-row end): every key
each sets away from the default is a physical parameter cited in its docs/sources.md table."""

import dataclasses
from pathlib import Path

import pytest

from drake_catch.scenario import Scenario, load_scenario

ROOT = Path(__file__).resolve().parents[1]
PAPER_LAB = ROOT / "examples" / "scenarios" / "paper_lab.yaml"
BOTTOM_ROW = ROOT / "examples" / "scenarios" / "paper_lab_bottom_row.yaml"
# Each lab's scenario -> the heading of its table in docs/sources.md.
LABS = {PAPER_LAB: "## The paper's lab (`examples/scenarios/paper_lab.yaml`)",
        BOTTOM_ROW: "## The paper's lab, in step at the bottom row"
                    " (`examples/scenarios/paper_lab_bottom_row.yaml`)"}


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


def paper_lab_table(heading: str = LABS[PAPER_LAB]) -> dict[str, str]:
    """The table under a heading of docs/sources.md: key -> its row."""
    text = (ROOT / "docs" / "sources.md").read_text()
    section = text[text.index(heading):]
    section = section[:section.index("\n## ", len(heading))]
    rows = {}
    for line in section.splitlines():
        if line.startswith("| `"):
            key = line.split("`")[1]
            rows[key] = line
    return rows


@pytest.mark.parametrize("lab", sorted(LABS), ids=lambda path: path.stem)
def test_every_key_the_paper_lab_changes_is_cited_with_its_value(lab):
    changed = changed_keys(load_scenario(lab), Scenario())
    assert len(changed) >= 4  # the lab is not the default
    rows = paper_lab_table(LABS[lab])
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


def test_the_bottom_row_lab_differs_from_the_lab_only_in_the_row_and_the_networks():
    # The other end of the one range the lab's middle row sits in, nothing else moved.
    lab, bottom = load_scenario(PAPER_LAB), load_scenario(BOTTOM_ROW)
    differ = changed_keys(bottom, lab)
    assert sorted(differ) == ["camera.colour_depth_offset_s", "perception.cnn_weights",
                              "predictor.cnn_weights"]
    assert bottom.camera.colour_depth_offset_s == pytest.approx(
        -bottom.camera.rolling_shutter_readout_s)
    for weights in (bottom.perception.cnn_weights, bottom.predictor.cnn_weights):
        assert (ROOT / weights).is_file(), weights
