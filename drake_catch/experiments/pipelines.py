"""The pipelines an experiment compares: a camera localiser and a predictor, by name.

A pipeline is `localizer+predictor`, any registered camera localiser with any
registered track predictor (drake_catch.registry), or `oracle`, the ground truth behind
the same latency: the limit of the cell. `colour+ballistic` is the paper's baseline,
`cnn+cnn` its learned pipeline, `colour+ekf` ours, `cnn_mask+...` our segmenting CNN
localiser (perception/cnn_mask_localizer.py). PIPELINES lists the ones an experiment
runs by default.
"""

from __future__ import annotations

import copy

from drake_catch.registry import LOCALIZERS, PREDICTORS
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
PAPER_THROWS = 20  # the paper's real-cell trial per pipeline (section V.B)
PAPER_CATCH_RATE = {"cnn+cnn": 0.80, "colour+cnn": 0.75, "colour+ballistic": 0.50,
                    "cnn+ballistic": 0.50}
PAPER_CATCH_RATE_TEXT = {"cnn+cnn": "80 %", "colour+cnn": "75 %",
                         "colour+ballistic": "about 50 %", "cnn+ballistic": "about 50 %"}


def pipeline_parts(name: str) -> tuple[str, str] | None:
    """(perception.localizer, predictor.name) of a pipeline name, or None if it is none."""
    if name in PIPELINES:
        return PIPELINES[name]
    localizer, plus, predictor = name.partition("+")
    if (plus and localizer in LOCALIZERS and predictor in PREDICTORS
            and PREDICTORS[predictor].needs_track):
        return localizer, predictor
    if not plus and name in PREDICTORS and not PREDICTORS[name].needs_track:
        return "none", name  # a predictor that needs no sensor, as the oracle
    return None


def check_pipeline(name: str) -> str:
    if pipeline_parts(name) is None:
        raise ScenarioError(
            f"unknown pipeline {name!r}; expected one of {', '.join(PIPELINES)}, or "
            f"LOCALIZER+PREDICTOR of the registered localisers "
            f"({', '.join(LOCALIZERS.names())}) and track predictors")
    return name


def apply_pipeline(scenario: Scenario, name: str) -> Scenario:
    """Sets the scenario's localiser and predictor to the pipeline's (in place)."""
    localizer, predictor = pipeline_parts(check_pipeline(name))
    scenario.perception.localizer = localizer
    scenario.predictor.name = predictor
    return scenario


def without_unread_weights(scenario: Scenario) -> Scenario:
    """A copy whose networks' weights keys that its pipeline never loads are the defaults.

    Only the networks read these keys, so two scenarios that differ only in them run the
    same throw under a pipeline that loads neither: what reusing records compares.
    """
    result = copy.deepcopy(scenario)
    localizer, defaults = resolve_localizer(result), Scenario()
    if localizer != "cnn":
        result.perception.cnn_weights = defaults.perception.cnn_weights
    if localizer != "cnn_mask":
        result.perception.cnn_mask_weights = defaults.perception.cnn_mask_weights
    if result.predictor.name != "cnn":
        result.predictor.cnn_weights = defaults.predictor.cnn_weights
        result.predictor.cnn_window = defaults.predictor.cnn_window
    return result


def pipeline_of(scenario: Scenario) -> str:
    """The pipeline name of a scenario's localiser and predictor, or 'localiser+predictor'."""
    pair = (resolve_localizer(scenario), scenario.predictor.name)
    for name, value in PIPELINES.items():
        if value == pair:
            return name
    return pair[1] if pair[0] == "none" else "+".join(pair)
