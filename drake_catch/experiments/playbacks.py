"""HTML playbacks of a few caught and a few missed throws, re-simulated from their seeds.

Each page is a Meshcat recording of the same throw that made the record; the page's
name says the pipeline, seed and the outcome of the re-simulation, and a re-simulation
that disagrees with its record is reported (it would mean a throw is not reproducible).
"""

from __future__ import annotations

import sys
from pathlib import Path

from drake_catch.cell import build_cell
from drake_catch.experiments.jobs import ThrowJob
from drake_catch.experiments.report import PLAYBACKS
from drake_catch.playback import playback_page, write_html_atomically


def choose_throws(records: list[dict], pipelines: list[str], per_outcome: int) -> list[dict]:
    """Up to `per_outcome` caught and as many missed throws, taking pipelines in turn."""
    chosen = []
    for caught in (True, False):
        queues = [[r for r in records if r["pipeline"] == p and r.get("status") == "ok"
                   and bool(r["caught"]) == caught] for p in pipelines]
        taken = 0
        while taken < per_outcome and any(queues):
            for queue in queues:
                if queue and taken < per_outcome:
                    chosen.append(queue.pop(0))
                    taken += 1
    return chosen


def page_name(record: dict, outcome: str) -> str:
    swept = "" if record.get("param") is None else f"_{record['param']}={record['value']}"
    return f"{record['pipeline']}_seed{record['seed']}{swept}_{outcome}.html"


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
