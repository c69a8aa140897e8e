"""Shared fixtures: one built catching cell per test session (building takes ~0.2 s, but
its home-posture IK and simulator are reused), and the EKF's seeded runs. The helpers they
use live in tests/simulation.py, which test modules import directly."""

import importlib.util
import os
import shutil

import pytest

from drake_catch.cell import build_cell
from drake_catch.scenario import Scenario
from tests.simulation import SENSOR_SEEDS, run_recording_radar, throw_for_seed, without_robot_safety


@pytest.fixture(scope="session")
def default_cell():
    """The default scenario without the robot's safety layer (see without_robot_safety)."""
    return build_cell(without_robot_safety(Scenario()))


# Session fixtures that take minutes to build: under pytest-xdist's `--dist loadgroup`
# (the README's test command) every test that uses one runs on the same worker, so each
# is built once. Other tests are grouped by module, so module fixtures are built once too.
_SHARED_FIXTURES = ("ekf_runs", "default_cell")


# What a `needs` marker may name, and how each is found: Debian's programs on PATH, the
# optional Python extras by import. setup.sh installs them all (the programs as root on
# Debian); CI (.ci/run sets DRAKE_CATCH_REQUIRE_TOOLS=1) fails a test whose tool is
# missing, anywhere else it is skipped with the reason.
_TOOLS = {
    "chromium": ("Debian's chromium", lambda: shutil.which("chromium") is not None),
    "dot": ("Graphviz's dot", lambda: shutil.which("dot") is not None),
    "ray": ("the [ray] extra", lambda: importlib.util.find_spec("ray") is not None),
    "realsense": ("the [realsense] extra (pyrealsense2)",
                  lambda: importlib.util.find_spec("pyrealsense2") is not None),
    "serial": ("the [radar] extra (pyserial)",
               lambda: importlib.util.find_spec("serial") is not None),
    "lcmlog": ("the [lcmlog] extra (lcm)",
               lambda: importlib.util.find_spec("lcm") is not None),
}


def pytest_runtest_setup(item):
    for marker in item.iter_markers("needs"):
        for tool in marker.args:
            what, found = _TOOLS[tool]
            if found():
                continue
            if os.environ.get("DRAKE_CATCH_REQUIRE_TOOLS") == "1":
                pytest.fail(f"needs {what}, which setup.sh installs: missing under CI")
            pytest.skip(f"needs {what} (setup.sh installs it)")


def pytest_collection_modifyitems(config, items):
    for item in items:
        shared = [name for name in _SHARED_FIXTURES if name in getattr(item, "fixturenames", ())]
        group = shared[0] if shared else item.nodeid.split("::")[0]
        item.add_marker(pytest.mark.xdist_group(group))


@pytest.fixture(scope="session")
def ekf_runs():
    """The default scenario with the EKF: seeded throws, with radar frames and tracks."""
    scenario = without_robot_safety(Scenario())
    scenario.predictor.name = "ekf"
    cell = build_cell(scenario)
    runs = []
    for seed in SENSOR_SEEDS:
        throw = throw_for_seed(cell, seed)
        runs.append((throw, *run_recording_radar(cell, throw)))
    return cell, runs
