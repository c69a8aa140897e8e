"""A throw to simulate: scenario, pipeline, distance, seed, and a swept parameter."""

from __future__ import annotations

from dataclasses import dataclass

from drake_catch.experiments.overrides import set_parameter
from drake_catch.experiments.pipelines import apply_pipeline
from drake_catch.scenario import Scenario, scenario_from_text


@dataclass(frozen=True)
class ThrowJob:
    """One throw of an experiment; `key` names it in the results (unique per run).

    scenario_yaml is the experiment's base scenario; the pipeline and, for sweeps,
    `param` = `value` are applied on top of it in the worker. `label` names the entry of
    a comparison, whose entries may share a pipeline.
    """

    scenario_yaml: str
    pipeline: str
    distance_m: float
    seed: int
    param: str | None = None
    value: float | int | str | bool | None = None
    label: str | None = None  # the compared entry's name (`experiment compare`)

    @property
    def key(self) -> str:
        swept = "" if self.param is None else f"|{self.param}={self.value!r}"
        return f"{self.label or self.pipeline}|{self.distance_m:.3f}|{self.seed}{swept}"

    @property
    def cell_key(self) -> tuple:
        """Throws with the same cell key share one built diagram."""
        return (self.scenario_yaml, self.pipeline, self.param, repr(self.value))

    def scenario(self) -> Scenario:
        scenario = scenario_from_text(self.scenario_yaml)
        if self.param is not None:
            scenario = set_parameter(scenario, self.param, self.value)
        return apply_pipeline(scenario, self.pipeline)
