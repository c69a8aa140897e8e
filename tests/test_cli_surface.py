"""Every subcommand, walked from the parser itself: its help, and a bad --out.

In-process (`drake_catch.commands.main`): the subprocess tests in test_cli.py keep the
real entry point honest; these walk the whole surface without paying for a process each.
"""

import argparse

import pytest

from drake_catch.commands import main
from drake_catch.commands.main import make_parser


def _leaves(parser: argparse.ArgumentParser, path: tuple[str, ...] = ()):
    """(words, parser) of every runnable subcommand."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield from _leaves(sub, (*path, name))
            return
    yield path, parser


LEAVES = dict(_leaves(make_parser()))
# What each command needs besides --out to get as far as checking it.
REQUIRED = {
    ("experiment", "sweep"): ["--param", "latency_s", "--values", "0.1"],
    ("experiment", "compare"): ["--entry", "a", "oracle", "default"],
    ("experiment", "budget"): ["--source", "radar", "perception.radar=false"],
    ("evaluate-predictors",): ["{recording}"],
}
BAD_OUT = "/proc/version/inside"  # under a file: neither a folder nor a file can be made


def test_the_walk_finds_every_subcommand():
    assert set(LEAVES) >= {("simulate",), ("diagram",), ("calibrate",), ("identify-flight",),
                           ("dataset", "localization"), ("dataset", "trajectories"),
                           ("train",), ("evaluate-localizers",), ("experiment", "catch-rate"),
                           ("experiment", "tof"), ("experiment", "sweep"),
                           ("experiment", "compare"), ("experiment", "budget"),
                           ("experiment", "latency"),
                           ("experiment", "plan"), ("experiment", "playbacks"), ("report",),
                           ("evaluate-predictors",)}


@pytest.mark.parametrize("words", sorted(LEAVES), ids=" ".join)
def test_every_subcommand_has_help(words, capsys):
    with pytest.raises(SystemExit) as exit_:
        main([*words, "--help"])
    assert exit_.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith(f"usage: drake-catch {' '.join(words)}")
    assert "options:" in out


OUT_COMMANDS = sorted(words for words, parser in LEAVES.items()
                      if any("--out" in action.option_strings for action in parser._actions))


def test_the_commands_that_write_take_out():
    assert len(OUT_COMMANDS) == 14
    assert ("simulate",) not in OUT_COMMANDS and ("report",) not in OUT_COMMANDS
    assert ("train",) not in OUT_COMMANDS  # it writes a weights file: --weights


# The commands whose --out is the one file they write; every other --out is a folder.
ONE_FILE_OUT = {("calibrate",), ("identify-flight",)}


@pytest.mark.parametrize("words", OUT_COMMANDS, ids=" ".join)
def test_out_is_a_folder_wherever_a_command_writes_several_files(words, tmp_path, capsys):
    """Given an existing file, a folder-writing command says so; a one-file command
    writes its YAML there (and refuses a folder instead)."""
    existing = tmp_path / "existing.txt"
    existing.write_text("")
    extra = [a.format(recording=existing) for a in REQUIRED.get(words, [])]
    target = existing if words not in ONE_FILE_OUT else tmp_path
    assert main([*words, *extra, "--out", str(target)]) == 2
    error = capsys.readouterr().err
    expected = "expected a folder" if words not in ONE_FILE_OUT else "expected a file path"
    assert expected in error, error


@pytest.mark.parametrize("words", OUT_COMMANDS, ids=" ".join)
def test_a_bad_out_gets_one_line_naming_it_and_exit_2(words, tmp_path, capsys):
    recording = tmp_path / "throw.csv"
    recording.write_text("time_s,x_m,y_m,z_m\n0.0,0,1,5\n0.01,0,1,4.9\n")
    extra = [arg.format(recording=recording) for arg in REQUIRED.get(words, [])]
    assert main([*words, *extra, "--out", BAD_OUT]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and f"--out {BAD_OUT}" in lines[0], captured.err


def _options(parser: argparse.ArgumentParser) -> set[str]:
    return {option for action in parser._actions for option in action.option_strings}


def test_one_name_per_meaning_for_seeds_and_throw_counts():
    """`--seed` is the first seed wherever throws are drawn; `--throws` is always a total,
    and the experiments' per-distance count has its own name."""
    for words, parser in LEAVES.items():
        options = _options(parser)
        assert "--first-seed" not in options, words
        if words[0] == "experiment" and words[1] not in ("plan", "playbacks"):
            assert "--throws" not in options and "--throws-per-distance" in options, words
            assert "--seed" in options, words


@pytest.mark.parametrize("argv, hint", [
    (["experiment", "tof", "--out", "/tmp/x", "--first-seed", "3"], "--first-seed is now --seed"),
    (["experiment", "tof", "--out", "/tmp/x", "--throws", "3"],
     "--throws is now --throws-per-distance"),
])
def test_an_old_option_name_gets_its_new_name(argv, hint, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and hint in err[0]


def test_options_are_never_abbreviated(capsys):
    """`--thr 2` must not silently mean --throws (or, in an experiment, another count)."""
    assert main(["simulate", "--thr", "2"]) == 2
    assert "unrecognized arguments: --thr" in capsys.readouterr().err
