"""Which throws an experiment plays back, and the names of their pages.

Shared by the report (which lists the pages) and `experiment playbacks` (which writes
them): the same records always give the same pages.
"""

from __future__ import annotations

import re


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


def playbacks_per_outcome(manifest: dict) -> int:
    """How many caught (and missed) throws the run played back: its --playbacks."""
    settings = manifest.get("settings", {})
    if "playbacks" in settings:
        return int(settings["playbacks"])
    found = re.search(r"--playbacks (\d+)", manifest.get("command", ""))
    if found:
        return int(found.group(1))
    return 2 if manifest.get("kind") in ("catch-rate", "tof", "sweep") else 0


def planned_pages(manifest: dict, records: list[dict]) -> list[str]:
    """The names of the pages the run played back (and `experiment playbacks` rewrites)."""
    chosen = choose_throws(records, manifest["settings"].get("pipelines", []),
                           playbacks_per_outcome(manifest))
    return [page_name(record, record["outcome"]) for record in chosen]
