"""The scenario reference page: every key, made from the dataclasses, and current."""

import dataclasses
from pathlib import Path

from drake_catch.scenario import Scenario
from drake_catch.scenario.reference import (
    accepted_values,
    field_comment,
    key_references,
    reference_page,
    unit_of,
)
from drake_catch.scenario.throw import ThrowConfig

PAGE = Path(__file__).resolve().parents[1] / "docs" / "scenario-reference.md"


def _leaf_keys(node, prefix=""):
    for item in dataclasses.fields(node):
        value = getattr(node, item.name)
        if dataclasses.is_dataclass(value):
            yield from _leaf_keys(value, f"{prefix}{item.name}.")
        else:
            yield f"{prefix}{item.name}"


def test_the_committed_page_is_the_one_the_dataclasses_make():
    assert PAGE.read_text() == reference_page(), (
        "run python -m drake_catch.scenario.reference docs/scenario-reference.md")


def test_every_key_is_on_the_page_once():
    keys = [r.key for r in key_references()]
    assert keys == list(_leaf_keys(Scenario())) and len(keys) == len(set(keys)) > 150
    text = PAGE.read_text()
    assert all(f"| `{key}` |" in text for key in keys)


def test_units_come_from_the_names():
    assert unit_of("distances_m") == "m" and unit_of("exposure_s") == "s"
    assert unit_of("stiffness_n_per_m") == "N/m" and unit_of("air_density_kg_m3") == "kg/m^3"
    assert unit_of("spin_median_rad_s") == "rad/s" and unit_of("fps") == ""


def test_accepted_values_are_the_validations_own_words():
    scenario = Scenario()
    assert accepted_values(scenario, ["throw", "object"], "piglet").startswith("one of piglet")
    assert accepted_values(scenario, ["throw", "aim_x_std_m"], 0.1) == "a number >= 0"
    assert accepted_values(scenario, ["judge", "robot_safety"], True) == "true or false"
    assert scenario == Scenario()  # probing changed a copy, not the scenario


def test_a_field_without_a_comment_shares_the_one_above_it():
    assert "Aim scatter" in field_comment(ThrowConfig, "aim_x_std_m")
    assert field_comment(ThrowConfig, "aim_y_std_m") == field_comment(ThrowConfig,
                                                                        "aim_x_std_m")
