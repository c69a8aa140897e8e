"""An error budget's table and chart: each source's cost in catches, per pipeline.

A source's cost is the catch rate with the source turned off minus the rate with it, on
the same throws, with Newcombe's paired 95 % interval; the sign test is on the throws
only one of the two caught. A positive cost means the source loses catches. A variant (the
source set another way) is reported as its change: the rate with it minus the rate as given.
"""

from __future__ import annotations

import json

from drake_catch.experiments.statistics import (
    paired_comparisons,
    paired_difference_interval,
    sign_test,
)


def entry_label(pipeline: str, source: str | None, variant: bool = False) -> str:
    """A pipeline's compared entry: its baseline, one source turned off, or one variant."""
    if source is None:
        return pipeline
    return f"{pipeline}, {source}" if variant else f"{pipeline}, {source} off"


def listed_settings(budget: dict) -> list[tuple[dict, bool]]:
    """A budget's sources, then its variants, each with whether it is a variant."""
    return ([(s, False) for s in budget["sources"]]
            + [(s, True) for s in budget.get("variants", [])])


def _caught_by_throw(records: list[dict], label: str) -> dict[tuple, bool]:
    return {(round(r["distance_m"], 3), r["seed"]): bool(r["caught"])
            for r in records if r.get("entry") == label}


def budget_rows(budget: dict, records: list[dict]) -> list[dict]:
    """Per pipeline and source (then variant): the catches on their common throws, the cost.

    A variant's row (`variant` true) gives its change from the baseline as its cost.
    """
    rows = []
    for pipeline in budget["pipelines"]:
        baseline = _caught_by_throw(records, entry_label(pipeline, None))
        for source, variant in listed_settings(budget):
            label = source["label"]
            off = _caught_by_throw(records, entry_label(pipeline, label, variant))
            common = sorted(baseline.keys() & off.keys())
            both = sum(baseline[k] and off[k] for k in common)
            only_off = sum(off[k] and not baseline[k] for k in common)
            only_with = sum(baseline[k] and not off[k] for k in common)
            neither = len(common) - both - only_off - only_with
            n = len(common)
            low, high = paired_difference_interval(both, only_off, only_with, neither)
            rows.append({
                "pipeline": pipeline, "source": label, "variant": variant,
                "settings": {k: v for k, v in source["settings"]}, "throws": n,
                "caught_with": both + only_with, "caught_without": both + only_off,
                "only_without": only_off, "only_with": only_with,
                "cost": (only_off - only_with) / n if n else None,
                "cost_95": [low, high] if n else None,
                "p_value": sign_test(only_off, only_with)})
    return rows


def _points(value: float) -> str:
    return f"{100 * value:+.1f}"


def budget_lines(rows: list[dict]) -> list[str]:
    """The budget's report section: a table of the sources' costs, one of the variants'."""
    sources = [r for r in rows if not r.get("variant")]
    variants = [r for r in rows if r.get("variant")]
    lines = []
    if sources:
        lines += _table_lines(sources, [
            "", "### The error budget", "",
            "Each source turned off on its own, on the same throws as the pipeline's "
            "baseline (every source on). Cost: the catch rate without the source minus the "
            "rate with it, in percentage points, with Newcombe's paired 95 % interval "
            "(method 10, Statistics in Medicine 17, 1998); + means the source loses "
            "catches. The sign test is the exact two-sided test on the throws only one "
            "of the two caught. A source that changes the flight (drag) keeps each throw's "
            "release point, aim, flight time and spin; only the launch velocity that meets "
            "them differs.", "",
            "| pipeline | source off | keys set | throws | caught with it | caught "
            "without it | cost [points] (95 %) | only without / only with | sign test p |",
             "|---|---|---|---|---|---|---|---|---|"])
        lines += ["", "![each source's cost per pipeline](budget.png)"]
    if variants:
        lines += _table_lines(variants, [
            "", "### Variants", "",
            "Each variant (a source set another way) on its own, on the same throws as the "
            "pipeline's baseline (the scenario as given). Change: the catch rate with the "
            "variant minus the rate as given, in percentage points, with Newcombe's paired "
            "95 % interval (method 10); the sign test is on the throws only one of the two "
            "caught.", "",
            "| pipeline | variant | keys set | throws | caught as given | caught with the "
            "variant | change [points] (95 %) | only with the variant / only as given | "
            "sign test p |",
            "|---|---|---|---|---|---|---|---|---|"])
        lines += ["", "![each variant's change per pipeline](variants.png)"]
    return lines


def _table_lines(rows: list[dict], lines: list[str]) -> list[str]:
    """The table's heading lines given, then a row per pipeline and source."""
    lines = list(lines)
    for row in rows:
        keys = ", ".join(f"`{k}: {json.dumps(v)}`" for k, v in row["settings"].items())
        if not row["throws"]:
            lines.append(f"| {row['pipeline']} | {row['source']} | {keys} | 0 | | | | | |")
            continue
        low, high = row["cost_95"]
        lines.append(
            f"| {row['pipeline']} | {row['source']} | {keys} | {row['throws']} | "
            f"{row['caught_with']} | {row['caught_without']} | {_points(row['cost'])} "
            f"({_points(low)} to {_points(high)}) | {row['only_without']} / "
            f"{row['only_with']} | {row['p_value']:.2g} |")
    return lines


def pipeline_pair_rows(budget: dict, records: list[dict]) -> list[dict]:
    """Per setting (as given, each source off, each variant): each pair of pipelines.

    On the same throws: who caught what the other missed, and the sign test.
    """
    pipelines = budget["pipelines"]
    settings = [(None, False)] + [(s["label"], v) for s, v in listed_settings(budget)]
    rows = []
    for label, variant in settings:
        entries = [entry_label(p, label, variant) for p in pipelines]
        pairs = paired_comparisons(records, entries)
        for i, first in enumerate(pipelines):
            for second in pipelines[i + 1:]:
                pair = pairs[(entries[i], entry_label(second, label, variant))]
                rows.append({"setting": label, "variant": variant, "first": first,
                             "second": second, **pair})
    return rows


def pipeline_pair_lines(rows: list[dict]) -> list[str]:
    """The pairs' table: one row per setting, one column per pair of pipelines."""
    pairs = list(dict.fromkeys((r["first"], r["second"]) for r in rows))
    if not pairs:
        return []
    lines = ["", "### The pipelines against each other", "",
             "Per setting, each pair of pipelines on the same throws: throws the first caught "
             "and the second missed / the other way round, and the exact two-sided sign "
             "test's p on those discordant throws.", "",
             "| setting | " + " | ".join(f"{a} against {b}" for a, b in pairs) + " |",
             "|---|" + "---|" * len(pairs)]
    settings = list(dict.fromkeys((r["setting"], r["variant"]) for r in rows))
    for label, variant in settings:
        name = "as given" if label is None else label if variant else f"{label} off"
        cells = {(r["first"], r["second"]): r for r in rows
                 if r["setting"] == label and r["variant"] == variant}
        lines.append(f"| {name} | " + " | ".join(
            f"+{cells[p]['only_first']} / -{cells[p]['only_second']} "
            f"(p = {cells[p]['p_value']:.2g})" for p in pairs) + " |")
    return lines

