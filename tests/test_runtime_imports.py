"""The closed loop runs the CNNs without the training code (issue 10's layering)."""

import subprocess
import sys

import pytest

PROBE = """
import sys
from drake_catch.cell import build_cell
from drake_catch.scenario import Scenario
scenario = Scenario()
scenario.perception.localizer = "cnn"
scenario.predictor.name = "cnn"
build_cell(scenario)
print(sorted(m for m in sys.modules if m.startswith("drake_catch.learning")))
"""


@pytest.mark.slow
def test_a_cnn_cell_builds_without_importing_drake_catch_learning():
    result = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True,
                            check=True)
    assert result.stdout.strip().splitlines()[-1] == "[]"


def test_the_networks_package_imports_nothing_of_learning():
    probe = ("import sys, drake_catch.networks.weights, drake_catch.networks.preprocess, "
             "drake_catch.networks.track_features; "
             "print([m for m in sys.modules if m.startswith('drake_catch.learning')])")
    result = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                            check=True)
    assert result.stdout.strip() == "[]"


@pytest.mark.slow
def test_a_colour_and_ekf_throw_runs_without_importing_torch():
    """The registry builds a localiser or predictor only when named: no CNN, no torch."""
    probe = """
import sys
from drake_catch.cell import build_cell
from drake_catch.scenario import Scenario
scenario = Scenario()
scenario.perception.localizer = "colour"
scenario.predictor.name = "ekf"
cell = build_cell(scenario)
result = cell.simulate(cell.sample_throw(5.12, 0))
print(result.perception.detections_camera > 0, "torch" in sys.modules)
"""
    result = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                            check=True)
    assert result.stdout.strip().splitlines()[-1] == "True False"
