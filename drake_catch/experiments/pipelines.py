"""The pipelines an experiment compares: a camera localiser and a predictor, by name.

`colour+ballistic` is the paper's baseline, `cnn+cnn` its learned pipeline, `colour+ekf`
ours, `cnn_mask+...` our segmenting CNN localiser (perception/cnn_mask_localizer.py),
and `oracle` the ground truth behind the same latency: the limit of the cell.
"""

from __future__ import annotations

from drake_catch.scenario import Scenario, ScenarioError, resolve_localizer

# name -> (perception.localizer, predictor.name)
PIPELINES: dict[str, tuple[str, str]] = {
    "oracle": ("none", "oracle"),
    "colour+ekf": ("colour", "ekf"),
    "colour+ballistic": ("colour", "ballistic"),
    "colour+cnn": ("colour", "cnn"),
    "cnn+ballistic": ("cnn", "ballistic"),
    "cnn+cnn": ("cnn", "cnn"),
    "cnn_mask+cnn": ("cnn_mask", "cnn"),
    "cnn_mask+ekf": ("cnn_mask", "ekf"),
}
# The paper's catch rates over 20 throws (section V.B; docs/sources.md), by our pipeline names.
PAPER_CATCH_RATE = {"cnn+cnn": 0.80, "colour+cnn": 0.75, "colour+ballistic": 0.50,
                    "cnn+ballistic": 0.50}
PAPER_CATCH_RATE_TEXT = {"cnn+cnn": "80 %", "colour+cnn": "75 %",
                         "colour+ballistic": "about 50 %", "cnn+ballistic": "about 50 %"}


def check_pipeline(name: str) -> str:
    if name not in PIPELINES:
        raise ScenarioError(f"unknown pipeline {name!r}; expected one of "
                            f"{', '.join(PIPELINES)}")
    return name


def apply_pipeline(scenario: Scenario, name: str) -> Scenario:
    """Sets the scenario's localiser and predictor to the pipeline's (in place)."""
    localizer, predictor = PIPELINES[check_pipeline(name)]
    scenario.perception.localizer = localizer
    scenario.predictor.name = predictor
    return scenario


def pipeline_of(scenario: Scenario) -> str:
    """The pipeline name of a scenario's localiser and predictor, or 'localiser+predictor'."""
    pair = (resolve_localizer(scenario), scenario.predictor.name)
    for name, value in PIPELINES.items():
        if value == pair:
            return name
    return "+".join(pair)
