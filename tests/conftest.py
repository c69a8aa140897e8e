"""Shared fixtures: one built catching cell per test session (building takes ~0.2 s,
but its home-posture IK and simulator are reused)."""

import pytest

from drake_catch.cell import build_cell
from drake_catch.scenario import Scenario


@pytest.fixture(scope="session")
def default_cell():
    return build_cell(Scenario())
