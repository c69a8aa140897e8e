"""The results plan and the committed studies: one folder per study, versions that agree,
steps that parse, and a plan run that compares what it made with what is committed."""

import json
import re
import shutil
from pathlib import Path

import pytest
from packaging.version import Version

from drake_catch import __version__
from drake_catch.commands import main
from drake_catch.commands.main import make_parser
from drake_catch.experiments.playback_choice import planned_pages
from drake_catch.experiments.report import load_results
from drake_catch.experiments.results_plan import differences, load_plan, refreshed

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "examples" / "results"
PLAN = RESULTS / "plan.yaml"
STUDIES = load_plan(PLAN).studies


def _manifest(name: str) -> dict | None:
    path = RESULTS / name / "experiment.json"
    return json.loads(path.read_text()) if path.exists() else None


def test_every_folder_is_one_study_of_the_plan_and_every_study_has_its_folder():
    folders = {p.name for p in RESULTS.iterdir() if p.is_dir()}
    assert folders == {study.name for study in STUDIES}


def test_no_folder_name_carries_a_version():
    assert not [s.name for s in STUDIES if re.search(r"_\d+\.\d+$", s.name)]


@pytest.mark.parametrize("study", [s for s in STUDIES if _manifest(s.name)], ids=lambda s: s.name)
def test_the_plan_the_records_and_the_package_agree_on_the_version(study):
    manifest = _manifest(study.name)
    assert study.made_with == manifest["version"]
    summary = RESULTS / study.name / "summary.json"
    if summary.exists():
        assert json.loads(summary.read_text())["version"] == manifest["version"]
    assert Version(manifest["version"]) <= Version(__version__)


@pytest.mark.parametrize("study", STUDIES, ids=lambda s: s.name)
def test_every_step_parses_and_names_files_that_exist(study):
    for step in study.steps:
        words = [w.replace("{out}", "/tmp/out").replace("{work}", "/tmp/work") for w in step.run]
        if words[0] == "python":
            assert (RESULTS / words[1]).resolve().is_file(), words[1]
            continue
        make_parser().parse_args(words)  # exits on an option the CLI does not have
        for word in words:
            if word.endswith(".yaml"):
                assert (RESULTS / word).resolve().is_file(), word


def test_the_results_page_lists_the_plan_as_it_is():
    text = (ROOT / "docs" / "results.md").read_text()
    assert "<!-- studies: examples/results/plan.yaml -->" in text
    assert refreshed(text, ROOT) == text, "run python -m drake_catch.experiments.results_plan"


@pytest.mark.parametrize("study", [s for s in STUDIES if (RESULTS / s.name / "report.md").exists()
                                   and _manifest(s.name)["kind"] not in ("compare", "latency")],
                         ids=lambda s: s.name)
def test_a_report_links_only_pages_that_experiment_playbacks_writes(study):
    """HTML is not committed: every playback link is a page the command re-makes."""
    folder = RESULTS / study.name
    report = (folder / "report.md").read_text()
    linked = re.findall(r"\]\(playbacks/([^)]+)\)", report)
    manifest, records, _ = load_results(folder)  # in plan order, as the runner chose them
    assert set(linked) == set(planned_pages(manifest, records))
    if linked:
        assert "drake-catch experiment playbacks DIR" in report


def test_differences_compare_counts_exactly_and_floats_closely():
    committed = {"version": "0.1.0", "rows": [{"caught": 5, "p50": 0.1234567}]}
    close = {"version": "9", "rows": [{"caught": 5, "p50": 0.12345671}]}
    assert differences(committed, close) == []
    found = differences(committed, {"version": "9", "rows": [{"caught": 6, "p50": 0.1234567}]})
    assert found == ["rows[0].caught: committed 5, now 6"]
    assert differences({"a": 1}, {"b": 1}) == ["a: only in the committed one",
                                               "b: only in the new one"]


TINY_PLAN = """studies:
  - name: tiny_tof
    question: Two oracle throws
    made_with: {version}
    steps:
      - run: [experiment, tof, --out, "{{out}}", --throws-per-distance, "1", --seed, "1000",
              --playbacks, "0", --workers, "1"]
"""


def test_a_plan_run_remakes_a_study_and_says_whether_it_matches(tmp_path, capsys):
    committed = tmp_path / "committed"
    committed.mkdir()
    plan = committed / "plan.yaml"
    plan.write_text(TINY_PLAN.format(version=__version__))
    new = tmp_path / "new"
    assert main(["experiment", "plan", "--plan", str(plan), "--out", str(new), "-q"]) == 0
    assert "tiny_tof: no summary.json to compare" in capsys.readouterr().out
    shutil.copytree(new / "tiny_tof", committed / "tiny_tof")
    # The same run again (it resumes: nothing left to simulate) matches its copy.
    assert main(["experiment", "plan", "--plan", str(plan), "--out", str(new), "-q"]) == 0
    assert "tiny_tof: the same as the committed result" in capsys.readouterr().out
    summary = committed / "tiny_tof" / "summary.json"
    data = json.loads(summary.read_text())
    data["records"] += 1
    summary.write_text(json.dumps(data))
    assert main(["experiment", "plan", "--plan", str(plan), "--out", str(new), "-q"]) == 1
    out = capsys.readouterr().out
    assert "made by this version: it should have matched" in out and "records" in out
    # A study made by an older version may differ: said, not failed.
    plan.write_text(TINY_PLAN.format(version="0.1.0"))
    assert main(["experiment", "plan", "--plan", str(plan), "--out", str(new), "-q"]) == 0
    assert "not expected to match" in capsys.readouterr().out


@pytest.mark.parametrize("argv, fragment", [
    (["experiment", "plan", "--out", "{tmp}", "--study", "nope"], "--study nope: not in"),
    (["experiment", "plan", "--plan", "{tmp}/none.yaml", "--list"], "no such file"),
    (["experiment", "plan", "--study", "tof"], "--out is needed"),
    (["experiment", "plan", "--plan", "{bad}", "--list"], "study name 'a' is empty or repeated"),
    (["experiment", "playbacks", "{tmp}"], "no experiment.json"),
])
def test_bad_plan_input_gets_one_line_and_exit_2(argv, fragment, tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("studies:\n  - {name: a, steps: [{run: [report, x]}]}\n"
                   "  - {name: a, steps: [{run: [report, x]}]}\n")
    argv = [a.format(tmp=tmp_path, bad=bad) for a in argv]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and fragment in err[0], err


@pytest.mark.slow
def test_playbacks_are_written_again_from_the_records_and_listed(tmp_path, capsys):
    folder = tmp_path / "tof"
    assert main(["experiment", "tof", "--out", str(folder), "--throws-per-distance", "1",
                 "--seed", "1000", "--playbacks", "0", "--workers", "1", "-q"]) == 0
    assert "## Playbacks" not in (folder / "report.md").read_text()  # none played back
    assert main(["experiment", "playbacks", str(folder), "--per-outcome", "1"]) == 0
    pages = sorted(p.name for p in (folder / "playbacks").glob("*.html"))
    assert len(pages) == 1 and pages[0].startswith("oracle_seed1000_")  # the first caught
    report = (folder / "report.md").read_text()
    assert f"(playbacks/{pages[0]})" in report and "experiment playbacks DIR" in report


# Studies with their records (a latency study's report is written as it runs).
EXPERIMENT_FOLDERS = sorted(p.parent.name for p in RESULTS.glob("*/records.jsonl"))


def _rebuilt_summary(name: str, tmp_path: Path, capsys) -> tuple[dict, Path]:
    """The study's summary as `report DIR` makes it again from the committed records."""
    copy = tmp_path / name
    shutil.copytree(RESULTS / name, copy)
    (copy / "summary.json").unlink()
    assert main(["report", str(copy)]) == 0
    capsys.readouterr()
    return json.loads((copy / "summary.json").read_text()), copy


@pytest.mark.parametrize("name", [
    pytest.param(name, marks=() if name == "all_pipelines" else pytest.mark.slow)
    for name in EXPERIMENT_FOLDERS])
def test_report_remakes_the_committed_summary_and_report_from_the_records(name, tmp_path,
                                                                          capsys):
    # The README's headline (all_pipelines) in the fast suite, every other study in the
    # slow stage: no simulation, only the records.
    summary, copy = _rebuilt_summary(name, tmp_path, capsys)
    committed = json.loads((RESULTS / name / "summary.json").read_text())
    assert differences(committed, summary) == []
    assert (copy / "report.md").read_text() == (RESULTS / name / "report.md").read_text()


def _caught_counts(node, found: set) -> set:
    """Every (caught, throws) pair of a summary, wherever its rows keep them."""
    if isinstance(node, dict):
        if isinstance(node.get("caught"), int) and isinstance(node.get("throws"), int):
            found.add((node["caught"], node["throws"]))
        for value in node.values():
            _caught_counts(value, found)
    elif isinstance(node, list):
        for value in node:
            _caught_counts(value, found)
    return found


def _study_names(text: str) -> list[str]:
    """The committed studies a text names by path, examples/results/NAME (not a tag's)."""
    names = re.findall(r"(?<![:/])examples/results/([a-z0-9_]+)", text)
    return [n for n in dict.fromkeys(names) if (RESULTS / n / "summary.json").exists()]


def _quoted_rows(page: Path):
    """(row, the studies it draws on) for each table row: those the row names, else those
    the paragraph above its table names."""
    paragraph, above, rows = [], "", []
    for line in page.read_text().splitlines():
        if line.startswith("|"):
            if paragraph:
                above, paragraph = " ".join(paragraph), []
            rows.append((line, _study_names(line) or _study_names(above)))
        elif line.strip():
            paragraph.append(line)
        elif paragraph:
            above, paragraph = " ".join(paragraph), []
    return rows


def test_a_docs_table_row_that_names_a_committed_study_quotes_its_summary():
    # A row drawing on studies of the tree with "caught/throws" over one of their throw
    # counts must show one of their summaries' counts. Rows over a subset of the throws
    # (other totals) and rows of tagged studies (v0.13.0:...) are not checked here.
    # 69 rows of the README and the docs are checked (at the issue-36 work).
    checked = []
    for page in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        for line, names in _quoted_rows(page):
            counts = set()
            for name in names:
                _caught_counts(json.loads((RESULTS / name / "summary.json").read_text()), counts)
            quoted = re.search(r"\b(\d+)/(\d+)\b", line)
            if not counts or not quoted:
                continue
            caught, throws = int(quoted.group(1)), int(quoted.group(2))
            if throws in {n for _, n in counts}:
                checked.append((page.name, (caught, throws) in counts, line[:90], names))
    assert len(checked) >= 60
    assert [row for row in checked if not row[1]] == []
