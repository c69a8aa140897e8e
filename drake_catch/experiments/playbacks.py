"""HTML playbacks of a few caught and a few missed throws, re-simulated from their seeds.

Each page is a Meshcat recording of the same throw that made the record; the page's
name says the pipeline, seed and the outcome of the re-simulation, and a re-simulation
that disagrees with its record is reported (it would mean a throw is not reproducible).
"""

from __future__ import annotations

import sys
from pathlib import Path

from drake_catch.arguments import UsageError
from drake_catch.cell import build_cell
from drake_catch.experiments.jobs import ThrowJob
from drake_catch.experiments.playback_choice import (
    choose_throws,
    page_name,
    playbacks_per_outcome,
)
from drake_catch.experiments.report import PLAYBACKS, ReportError, build_report, load_results
from drake_catch.playback import playback_page, write_html_atomically


def write_playbacks(folder: Path, scenario_yaml: str, records: list[dict], pipelines: list[str],
                    per_outcome: int) -> list[Path]:
    """Re-simulates the chosen throws with Meshcat recording; returns the pages written."""
    chosen = choose_throws(records, pipelines, per_outcome)
    if not chosen:
        return []
    from pydrake.geometry import Meshcat

    out = Path(folder) / PLAYBACKS
    out.mkdir(exist_ok=True)
    meshcat = Meshcat()
    pages = []
    for record in chosen:
        job = ThrowJob(scenario_yaml, record["pipeline"], record["distance_m"], record["seed"],
                       record.get("param"), record.get("value"))
        cell = build_cell(job.scenario(), meshcat=meshcat)
        result = cell.simulate(cell.sample_throw(job.distance_m, job.seed), record=True)
        outcome = result.outcome.outcome
        if outcome != record["outcome"]:
            print(f"drake-catch: warning: {job.key} re-simulated as {outcome}, recorded as "
                  f"{record['outcome']}", file=sys.stderr)
        path = out / page_name(record, outcome)
        page_record = {**record, "outcome": outcome,
                       "miss_distance_m": result.outcome.miss_distance_m}
        write_html_atomically(playback_page(meshcat.StaticHtml(), page_record), path)
        pages.append(path)
    return pages


def rewrite_playbacks(folder: Path, per_outcome: int | None = None) -> list[Path]:
    """`experiment playbacks DIR`: the run's pages again, from its records; then its report."""
    try:
        manifest, records, _ = load_results(Path(folder))
    except ReportError as error:
        raise UsageError(str(error)) from None
    if manifest["kind"] in ("compare", "latency"):
        raise UsageError(f"{folder}: a {manifest['kind']} experiment has no playbacks")
    count = playbacks_per_outcome(manifest) if per_outcome is None else per_outcome
    pages = write_playbacks(folder, manifest["scenario_yaml"], records,
                            manifest["settings"]["pipelines"], count)
    build_report(folder)
    return pages
