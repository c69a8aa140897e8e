"""Every command the README and the docs show as a line to type: it parses, the files it
names exist, and the fast ones run (in-process, on the machine's tuning seeds)."""

import re
import shlex
from pathlib import Path

import pytest

from drake_catch.commands import main
from drake_catch.commands.main import make_parser

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
PROMPT = ".venv/bin/drake-catch "


def _shown_commands() -> list[tuple[str, list[str]]]:
    """(page, argv) of every line that starts with the command, continuations joined."""
    found = []
    for page in PAGES:
        text = re.sub(r"\\\n\s*", " ", page.read_text())
        for line in text.splitlines():
            line = line.strip().removeprefix("$ ")
            if line.startswith(PROMPT):
                words = shlex.split(line[len(PROMPT):].split(" #")[0])
                found.append((page.name, words))
        for inline in re.findall(r"`(\.venv/bin/drake-catch [^`]+)`", text):
            found.append((page.name, shlex.split(inline[len(PROMPT):])))
    return found


SHOWN = _shown_commands()
GLOBAL = ("-v", "--verbose", "-q", "--quiet")


def test_the_docs_show_commands_of_every_kind():
    assert len(SHOWN) > 30
    assert {argv[0] for _, argv in SHOWN} >= {"simulate", "experiment", "dataset", "train",
                                               "report", "evaluate-predictors", "calibrate",
                                               "identify-flight"}


@pytest.mark.parametrize("page, argv", SHOWN, ids=[f"{p}: {' '.join(a)}" for p, a in SHOWN])
def test_every_shown_command_parses_and_names_files_that_exist(page, argv):
    args = make_parser().parse_args([a for a in argv if a not in GLOBAL])
    for name in ("scenario", "plan"):
        path = getattr(args, name, None)
        if path is not None and path.parts[:1] == ("examples",):
            assert (ROOT / path).is_file(), f"{page}: {path}"
    for *_, scenario in getattr(args, "entry", None) or []:
        if scenario.startswith("examples/"):
            assert (ROOT / scenario).is_file(), f"{page}: {scenario}"


def _fast(argv: list[str]) -> bool:
    """Seconds, not minutes: a listing, or at most two simulated throws without a CNN."""
    if argv[:3] == ["experiment", "plan", "--list"]:
        return True
    if argv[0] != "simulate" or "--html" in argv or "--scenario" in argv:
        return False
    if "--lcm" in argv:  # a throw over LCM takes half a minute: tests/test_lcm_cell.py
        return False
    throws = int(argv[argv.index("--throws") + 1]) if "--throws" in argv else 1
    return throws <= 2 and "cnn" not in argv


FAST = [(page, argv) for page, argv in SHOWN if _fast(argv)]


@pytest.mark.parametrize("page, argv", FAST, ids=[f"{p}: {' '.join(a)}" for p, a in FAST])
def test_the_fast_ones_run(page, argv, monkeypatch, capsys):
    monkeypatch.chdir(ROOT)
    assert main(argv) == 0, capsys.readouterr().err
    assert capsys.readouterr().out.strip()


def test_some_shown_commands_are_fast_enough_to_run():
    assert len(FAST) >= 3
