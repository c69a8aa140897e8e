"""The README is a front door: short, its numbers made from committed results, its links
and commands real."""

import re
import shlex
from pathlib import Path

import pytest

from drake_catch.commands.main import make_parser
from drake_catch.experiments.headline import BLOCK, headline_table, refreshed

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def test_it_is_short():
    assert len(README.splitlines()) <= 300


def test_its_headline_tables_are_the_committed_studies_summaries():
    default_lab, paper_lab = BLOCK.finditer(README)
    for match in (default_lab, paper_lab):
        assert (ROOT / match.group("folder") / "summary.json").is_file()
    assert refreshed(README, ROOT) == README
    rows = [line for line in default_lab.group("table").splitlines() if line.startswith("| ")]
    assert len(rows) >= 12 and rows[1].startswith("| oracle | 400/400")
    assert "| colour+ekf | 359/400 (90 %) | 86-92 % |" in default_lab.group("table")
    assert paper_lab.group("folder") == "examples/results/paper_lab"
    assert "| colour+cnn | 322/400 (80 %) | 76-84 % | 75 % | 53-89 % |" in paper_lab.group("table")


def test_the_headline_check_sees_a_changed_number():
    changed = README.replace("| colour+ekf | 359/400", "| colour+ekf | 360/400")
    assert refreshed(changed, ROOT) != changed


def test_the_paper_gets_its_own_interval():
    table = headline_table(ROOT / "examples/results/all_pipelines")
    # 16 of 20 caught: Wilson 58-92 %.
    assert "| cnn+cnn | 196/400 (49 %) | 44-54 % | 80 % | 58-92 % |" in table


LINKS = re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", README)


@pytest.mark.parametrize("target", sorted(set(LINKS)))
def test_every_link_points_at_a_file(target):
    assert target.startswith("http") or (ROOT / target).exists()


def _commands(text: str) -> list[list[str]]:
    """Every `.venv/bin/drake-catch ...` line of the README, continuations joined."""
    joined = re.sub(r"\\\n\s*", " ", text)
    return [shlex.split(line.split("#")[0])[1:] for line in joined.splitlines()
            if line.startswith(".venv/bin/drake-catch ")]


COMMANDS = _commands(README)


def test_the_readme_shows_a_command_of_each_use():
    used = {argv[0] for argv in COMMANDS}
    assert used >= {"simulate", "experiment", "evaluate-predictors", "calibrate",
                    "identify-flight", "dataset", "train"}


@pytest.mark.parametrize("argv", COMMANDS, ids=" ".join)
def test_every_command_it_shows_parses_and_names_files_that_exist(argv):
    args = make_parser().parse_args([a for a in argv if a not in ("-v", "-q")])
    scenario = getattr(args, "scenario", None)
    if scenario is not None and scenario.parts[:1] == ("examples",):
        assert (ROOT / scenario).is_file()
