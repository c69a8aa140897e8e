"""The README's headline table, made from a committed study's summary, never by hand.

    python -m drake_catch.experiments.headline README.md

rewrites the block between `<!-- headline: FOLDER -->` and `<!-- /headline -->` from
FOLDER/summary.json; tests/test_readme.py checks that the README holds what this makes.
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

from drake_catch.experiments.pipelines import (
    PAPER_CATCH_RATE,
    PAPER_CATCH_RATE_TEXT,
    PAPER_THROWS,
)
from drake_catch.experiments.statistics import wilson_interval
from drake_catch.files import refresh_file
from drake_catch.scenario import scenario_from_text

BLOCK = re.compile(r"(<!-- headline: (?P<folder>[^ ]+) -->\n)(?P<table>.*?)(<!-- /headline -->)",
                   re.S)


def _percent(low: float, high: float) -> str:
    return f"{100 * low:.0f}-{100 * high:.0f} %"


def headline_table(folder: Path, name: str | None = None) -> str:
    """One row per compared pipeline: caught of n held-out throws, its interval, the paper's.

    `name`: how the table names the study's folder (default: the path as given).
    """
    summary = json.loads((folder / "summary.json").read_text())
    entries = {e["label"]: e for e in summary["settings"]["entries"]}
    first = summary["settings"]["first_seed"]
    throws = max(s["throws"] for s in summary["pipelines"].values())
    safety = {scenario_from_text(e["scenario_yaml"]).judge.robot_safety
              for e in entries.values()}
    lines = [f"Held-out seeds {first}-{first + throws - 1}, the same {throws} throws for "
             f"every pipeline, both distances (drake-catch {summary['version']}, "
             f"`{name or folder}`, "
             f"Franka's safety layer {'on' if safety == {True} else 'off'}); 95 % Wilson "
             f"intervals; the paper's {PAPER_THROWS} real throws each, with their interval.",
             "",
             "| pipeline | caught | 95 % interval | the paper | the paper's interval |",
             "|---|---|---|---|---|"]
    for label, row in summary["pipelines"].items():
        pipeline = entries[label]["pipeline"]
        paper, paper_interval = "", ""
        if pipeline in PAPER_CATCH_RATE and label == pipeline:
            paper = PAPER_CATCH_RATE_TEXT[pipeline]
            caught = round(PAPER_CATCH_RATE[pipeline] * PAPER_THROWS)
            paper_interval = _percent(*wilson_interval(caught, PAPER_THROWS))
        lines.append(f"| {label} | {row['caught']}/{row['throws']} "
                     f"({100 * row['catch_rate']:.0f} %) | {_percent(*row['catch_rate_95'])} "
                     f"| {paper} | {paper_interval} |")
    return "\n".join(lines) + "\n"


def refreshed(text: str, root: Path) -> str:
    """The text with every headline block made again from its folder (relative to root)."""
    def make(match: re.Match) -> str:
        table = headline_table(root / match.group("folder"), match.group("folder"))
        return f"{match.group(1)}{table}{match.group(4)}"
    return BLOCK.sub(make, text)


def main(argv: list[str]) -> int:
    if len(argv) != 1:
        print("usage: python -m drake_catch.experiments.headline README.md", file=sys.stderr)
        return 2
    path = Path(argv[0])
    text = refresh_file(path, lambda old: refreshed(old, path.resolve().parent))
    print(f"{path}: {len(BLOCK.findall(text))} headline table(s) made from their summaries")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
