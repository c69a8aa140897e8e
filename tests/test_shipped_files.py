"""Every shipped scenario loads, and every weights file it names fits the scenario.

A scenario under examples/results/ that names a weights file the checkout lacks, or one
trained for another window or camera, would fail only when a user ran it; this finds it
without simulating. Each weights file in models/ also has its model card and report.
"""

from pathlib import Path

import pytest

from drake_catch.networks.track_features import FEATURES
from drake_catch.networks.weights import MODELS_DIR, check_camera, load_weights, weights_path
from drake_catch.scenario import load_scenario

SCENARIOS = sorted((Path(__file__).resolve().parents[1] / "examples" / "scenarios").glob("*.yaml"))


def test_the_scenarios_folder_has_scenarios():
    assert len(SCENARIOS) >= 10


@pytest.mark.parametrize("path", SCENARIOS, ids=[p.name for p in SCENARIOS])
def test_a_shipped_scenario_loads_and_its_weights_fit_it(path):
    scenario = load_scenario(path)
    predictor = scenario.predictor
    model, metadata = load_weights(weights_path(predictor.cnn_weights, "predictor"),
                                   "predictor", [predictor.cnn_window, FEATURES])
    assert metadata["input_shape"] == [predictor.cnn_window, FEATURES]
    perception = scenario.perception
    for text, network in ((perception.cnn_weights, "localizer"),
                          (perception.cnn_mask_weights, "segmenter")):
        weights = weights_path(text, network)
        _, metadata = load_weights(weights, network)
        check_camera(weights, metadata, scenario.camera)


# A training's checkpoint (`*.checkpoint.pt`, git-ignored) is not a shipped network.
SHIPPED_WEIGHTS = sorted(p for p in MODELS_DIR.glob("*.pt")
                         if not p.name.endswith(".checkpoint.pt"))


@pytest.mark.parametrize("weights", SHIPPED_WEIGHTS, ids=lambda p: p.name)
def test_every_shipped_network_has_its_card_and_training_report(weights):
    assert weights.with_suffix(".md").is_file()
    assert weights.with_suffix(".json").is_file()
    card = weights.with_suffix(".md").read_text()
    assert weights.name in card
