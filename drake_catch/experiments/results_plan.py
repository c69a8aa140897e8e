"""The results plan: every committed study, the version that made it, and how to re-make it.

`examples/results/plan.yaml` lists one study per folder of `examples/results`. Running a
study (`drake-catch experiment plan --out DIR --study NAME`) runs its steps, each a
drake-catch command line (or a Python script's) in a process of its own, with `{out}` the
study's new folder, and then compares the new summary with the committed one: a study
made by this version must come out the same; one made by an older version may not.
"""

# No `from __future__ import annotations`: yaml_load_typed reads the field types.
import dataclasses as dc
import json
import math
import re
import subprocess
import sys
from pathlib import Path

from pydrake.common.yaml import yaml_load_typed

from drake_catch import __version__
from drake_catch.arguments import UsageError
from drake_catch.assets import checkout_folder
from drake_catch.files import refresh_file

SUMMARY = "summary.json"
# Keys of a summary that say how, not what: who made it, with which options, what it reused.
NOT_COMPARED = frozenset({"version", "settings", "verification"})
RELATIVE_TOLERANCE = 1e-6  # another CPU may round a float differently; a count may not differ


@dc.dataclass
class Step:
    """A command line: a drake-catch one, or `python SCRIPT ...`; stdout: a file for its output."""

    run: list[str] = dc.field(default_factory=list)
    stdout: str = ""


@dc.dataclass
class Study:
    """One folder of results: the question it answers, the version that made it, its steps."""

    name: str = ""
    question: str = ""
    made_with: str = ""  # the version in the records; "" where the files record none
    steps: list[Step] = dc.field(default_factory=list)


@dc.dataclass
class ResultsPlan:
    studies: list[Study] = dc.field(default_factory=list)


def load_plan(path: Path) -> ResultsPlan:
    """The plan file, checked: names unique, every study with steps."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        raise UsageError(f"--plan {path}: cannot read it ({error})") from None
    try:
        plan = yaml_load_typed(schema=ResultsPlan, data=text)
    except RuntimeError as error:
        first_line = str(error).strip().splitlines()[0] if str(error).strip() else "bad YAML"
        raise UsageError(f"{path}: not a results plan ({first_line})") from None
    seen = set()
    for study in plan.studies:
        if not study.name or study.name in seen:
            raise UsageError(f"{path}: study name {study.name!r} is empty or repeated")
        if not study.steps or any(not step.run for step in study.steps):
            raise UsageError(f"{path}: study {study.name} needs steps, each with a `run` list")
        seen.add(study.name)
    return plan


def choose(plan: ResultsPlan, names: list[str], path: Path) -> list[Study]:
    """The named studies in the plan's order, or all of them; an unknown name is refused."""
    known = {study.name for study in plan.studies}
    unknown = [name for name in names if name not in known]
    if unknown:
        raise UsageError(f"--study {unknown[0]}: not in {path} (`drake-catch experiment plan "
                         "--list` names its studies)")
    return [study for study in plan.studies if not names or study.name in names]


def command_line(step: Step, out: Path, work: Path, quiet: bool = False) -> list[str]:
    """The step's argv with {out} and {work} filled in, ready for subprocess."""
    words = [word.replace("{out}", str(out)).replace("{work}", str(work)) for word in step.run]
    if words[0] == "python":
        return [sys.executable, *words[1:]]
    return [sys.executable, "-m", "drake_catch", *words, *(["-q"] if quiet else [])]


def run_study(study: Study, out_root: Path, cwd: Path, quiet: bool = False) -> int:
    """Runs the study's steps in order into out_root/NAME; the first failing exit code stops."""
    out = Path(out_root).resolve() / study.name
    work = Path(out_root).resolve() / ".work" / study.name
    out.mkdir(parents=True, exist_ok=True)
    for step in study.steps:
        argv = command_line(step, out, work, quiet)
        print(f"{study.name}: {' '.join(step.run)}", file=sys.stderr, flush=True)
        if step.stdout:
            with open(out / step.stdout, "w", encoding="utf-8") as output:
                code = subprocess.run(argv, cwd=cwd, stdout=output).returncode
        else:
            code = subprocess.run(argv, cwd=cwd).returncode
        if code != 0:
            return code
    return 0


def differences(committed, new, path: str = "") -> list[str]:
    """Where two summaries differ: counts exactly, floats to RELATIVE_TOLERANCE."""
    if isinstance(committed, dict) and isinstance(new, dict):
        found = []
        for key in sorted(set(committed) | set(new), key=str):
            if path == "" and key in NOT_COMPARED:
                continue
            where = f"{path}.{key}" if path else str(key)
            if key not in committed or key not in new:
                found.append(f"{where}: only in the {'new' if key in new else 'committed'} one")
            else:
                found += differences(committed[key], new[key], where)
        return found
    if isinstance(committed, list) and isinstance(new, list):
        if len(committed) != len(new):
            return [f"{path}: {len(committed)} items committed, {len(new)} now"]
        return [d for i, (a, b) in enumerate(zip(committed, new)) for d in
                differences(a, b, f"{path}[{i}]")]
    if isinstance(committed, float) or isinstance(new, float):
        if (isinstance(committed, (int, float)) and isinstance(new, (int, float))
                and math.isclose(committed, new, rel_tol=RELATIVE_TOLERANCE, abs_tol=1e-12)):
            return []
    elif committed == new:
        return []
    return [f"{path}: committed {committed!r}, now {new!r}"]


def compare_study(study: Study, committed_root: Path, out_root: Path) -> tuple[bool, str]:
    """(agrees, one line) for the study's new summary against the committed one."""
    committed = Path(committed_root) / study.name / SUMMARY
    new = Path(out_root) / study.name / SUMMARY
    if not committed.exists() or not new.exists():
        return True, f"{study.name}: no {SUMMARY} to compare (its files are its result)"
    found = differences(json.loads(committed.read_text(encoding="utf-8")),
                        json.loads(new.read_text(encoding="utf-8")))
    if not found:
        return True, f"{study.name}: the same as the committed result"
    expected = study.made_with != __version__
    why = (f"made by {study.made_with}, this is {__version__}: not expected to match"
           if expected else "made by this version: it should have matched")
    return expected, (f"{study.name}: differs from the committed result ({why}); "
                      f"{len(found)} differences, the first: {found[0]}")


def run_plan(path: Path, out_root: Path, names: list[str], quiet: bool = False) -> int:
    """Runs the chosen studies, then says study by study whether they match; the exit code."""
    path = Path(path)
    plan = load_plan(path)
    studies = choose(plan, names, path)
    for study in studies:
        code = run_study(study, out_root, cwd=path.parent, quiet=quiet)
        if code != 0:
            print(f"drake-catch: study {study.name} stopped: a step exited with {code}",
                  file=sys.stderr)
            return code
    verdicts = [compare_study(study, path.parent, out_root) for study in studies]
    for _, line in verdicts:
        print(line)
    return 0 if all(agrees for agrees, _ in verdicts) else 1


def list_plan(path: Path) -> int:
    """Prints each study: name, version, question."""
    for study in load_plan(Path(path)).studies:
        print(f"{study.name:32s} {study.made_with or '-':8s} {study.question}")
    return 0


STUDIES_BLOCK = re.compile(r"(<!-- studies: (?P<plan>\S+) -->\n)(.*?)(<!-- /studies -->)", re.S)


def studies_table(plan_path: Path) -> str:
    """A Markdown table of the plan's studies: question, version, records, folder."""
    plan = load_plan(plan_path)
    lines = ["| study | question | made by | records |", "|---|---|---|---|"]
    for study in plan.studies:
        summary = plan_path.parent / study.name / SUMMARY
        records = (json.loads(summary.read_text(encoding="utf-8")).get("records", "-")
                   if summary.exists() else "-")
        lines.append(f"| `{study.name}` | {study.question} | {study.made_with or '-'} "
                     f"| {records} |")
    return "\n".join(lines) + "\n"


def refreshed(text: str, root: Path) -> str:
    """The text with every studies block made again from its plan (relative to root)."""
    return STUDIES_BLOCK.sub(
        lambda match: f"{match.group(1)}{studies_table(root / match.group('plan'))}"
                      f"{match.group(4)}", text)


def main(argv: list[str]) -> int:
    """`python -m drake_catch.experiments.results_plan docs/results.md`: its studies table."""
    if len(argv) != 1:
        print("usage: python -m drake_catch.experiments.results_plan docs/results.md",
              file=sys.stderr)
        return 2
    path = Path(argv[0])
    text = refresh_file(path, lambda old: refreshed(old, checkout_folder("examples").parent))
    print(f"{path}: {len(STUDIES_BLOCK.findall(text))} studies table(s) made from the plan")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
