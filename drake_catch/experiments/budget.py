"""`experiment budget`: what each error source costs each pipeline, on the same throws.

Each pipeline runs the scenario as given (its baseline) and, for each named source, the
same scenario with that source turned off (one or more keys set), as entries of one
comparison on the same seeds. The report gives, per pipeline and source, the catches with
and without the source, the change in catch rate with Newcombe's paired interval, and the
sign test on the throws only one of the two caught. A source may change the flight
(`aerodynamics`): the throws stay the same (release point, aim, flight time, spin), only
the launch velocity that meets them differs. A variant is a source set another way rather
than turned off (an unsourced choice's other ends, say); its change is reported the same way.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from drake_catch.arguments import UsageError
from drake_catch.experiments.budget_report import entry_label
from drake_catch.experiments.compare import CompareRequest, Entry, run_entries
from drake_catch.experiments.overrides import parse_value, set_parameter
from drake_catch.experiments.pipelines import check_pipeline
from drake_catch.scenario import Scenario, ScenarioError, dump_scenario, load_scenario

# A source may change how the toy flies, never where and when it is thrown.
SAME_SECTIONS = ("seed", "throw")


def option_name(variant: bool) -> str:
    """The command-line option a source (or variant) comes from, for error messages."""
    return "--variant" if variant else "--source"


@dataclass(frozen=True)
class Source:
    """An error source and the scenario keys that turn it off (or, a variant, set it so)."""

    label: str
    settings: tuple[tuple[str, object], ...]
    variant: bool = False

    @property
    def flag(self) -> str:
        return option_name(self.variant)

    def describe(self) -> str:
        return ", ".join(f"{key}={value!r}" for key, value in self.settings)


@dataclass(frozen=True)
class BudgetRequest:
    """`experiment budget`: pipelines, sources and the throws they share."""

    out: Path
    scenario: Path | None
    pipelines: tuple[str, ...]
    sources: tuple[tuple[str, ...], ...]  # (LABEL, KEY=VALUE, ...) as given
    throws: int
    first_seed: int
    workers: int | None = None
    ray: str | None = None
    reuse: tuple[Path, ...] = ()
    verify: int = 3
    progress: bool = True
    variants: tuple[tuple[str, ...], ...] = ()  # (LABEL, KEY=VALUE, ...) as given


def parse_source(values: list[str] | tuple[str, ...], scenario: Scenario,
                 variant: bool = False) -> Source:
    """A source (or variant) from its LABEL KEY=VALUE...; UsageError naming what is wrong."""
    flag = option_name(variant)
    label, *assignments = values
    where = f"{flag} {label}"
    if not label.strip() or any(c in label for c in "|,="):
        raise UsageError(f"{flag} {label!r}: a label must be non-empty, without '|', ',' "
                         "or '='")
    if not assignments:
        what = "sets the variant" if variant else "turns the source off"
        raise UsageError(f"{where}: name at least one KEY=VALUE that {what}")
    settings = []
    for assignment in assignments:
        key, equals, text = assignment.partition("=")
        if not equals or not key or not text:
            raise UsageError(f"{where}: {assignment!r} is not KEY=VALUE")
        settings.append((key, parse_value(text)))
    source = Source(label, tuple(settings), variant)
    off = source_off(scenario, source)  # every key and value checked now
    for section in SAME_SECTIONS:
        if getattr(off, section) != getattr(scenario, section):
            raise UsageError(f"{where}: its keys change the scenario's {section}; a source "
                             "or variant may change how the throws fly, not where and when "
                             "they are thrown")
    return source


def source_off(scenario: Scenario, source: Source) -> Scenario:
    """The scenario with the source turned off (or variant set); UsageError for a bad key."""
    for key, value in source.settings:
        try:
            scenario = set_parameter(scenario, key, value)
        except ScenarioError as error:
            raise UsageError(f"{source.flag} {source.label}: {error}") from None
    return scenario


def budget_entries(scenario: Scenario, scenario_name: str, pipelines: list[str],
                   sources: list[Source]) -> list[Entry]:
    """Per pipeline: its baseline, then one entry per source turned off (or variant)."""
    entries = []
    for pipeline in pipelines:
        entries.append(Entry(entry_label(pipeline, None), pipeline, scenario_name,
                             dump_scenario(scenario)))
        for source in sources:
            label = entry_label(pipeline, source.label, source.variant)
            entries.append(Entry(label, pipeline, f"{scenario_name} with {source.describe()}",
                                 dump_scenario(source_off(scenario, source))))
    return entries


def run_budget(request: BudgetRequest) -> tuple[dict, list[dict]]:
    """Checks pipelines and sources, then runs every entry as one comparison."""
    try:
        scenario = Scenario() if request.scenario is None else load_scenario(request.scenario)
        pipelines = [check_pipeline(p) for p in request.pipelines]
    except ScenarioError as error:
        raise UsageError(str(error)) from None
    if len(set(pipelines)) != len(pipelines):
        raise UsageError("--pipelines: a pipeline is given twice")
    if not request.sources and not request.variants:
        raise UsageError("name at least one --source LABEL KEY=VALUE or --variant LABEL "
                         "KEY=VALUE")
    sources = ([parse_source(values, scenario) for values in request.sources]
               + [parse_source(values, scenario, variant=True) for values in request.variants])
    labels = [s.label for s in sources]
    if len(set(labels)) != len(labels):
        twice = next(s for i, s in enumerate(sources) if s.label in labels[:i])
        raise UsageError(f"{twice.flag} {twice.label}: the label is given twice")
    name = "default" if request.scenario is None else str(request.scenario)
    entries = budget_entries(scenario, name, pipelines, sources)
    compare = CompareRequest(out=request.out, entry=(), throws=request.throws,
                             first_seed=request.first_seed, workers=request.workers,
                             ray=request.ray, reuse=request.reuse, verify=request.verify,
                             progress=request.progress)
    def listed(variant: bool) -> list[dict]:
        return [{"label": s.label, "settings": [[k, v] for k, v in s.settings]}
                for s in sources if s.variant == variant]

    budget = {"pipelines": pipelines, "sources": listed(False)}
    if request.variants:  # stored only when given: earlier budgets' manifests stay the same
        budget["variants"] = listed(True)
    return run_entries(compare, entries, SAME_SECTIONS, budget=budget)
