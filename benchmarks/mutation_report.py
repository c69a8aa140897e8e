"""The mutation score of the core, per module, from mutmut's results.

    .venv/bin/mutmut run --max-children 2      # [tool.mutmut] in pyproject.toml
    python benchmarks/mutation_report.py [--survivors]

Reads mutmut's per-file results (`mutants/**/*.py.meta`) and prints, per mutated module,
how many mutants the fast unit tests killed, how many survived, how many no test reaches,
and the score killed / (killed + survived + no tests). With --survivors, every survivor by
name (`mutmut show NAME` prints its diff). Asserts nothing.
"""

from __future__ import annotations

import argparse
import json
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
# mutmut's exit codes (mutmut/stats.py): 1 and 3 kill, 0 survives, 5 and 33 reach no test.
KILLED, SURVIVED, NO_TESTS, TIMEOUT = {1, 3}, {0}, {5, 33}, {36, 24, -24, 152, 255}


def status(code) -> str:
    for name, codes in (("killed", KILLED), ("survived", SURVIVED), ("no tests", NO_TESTS),
                        ("timeout", TIMEOUT)):
        if code in codes:
            return name
    return "not checked" if code is None else "other"


def results(root: Path) -> dict[str, dict[str, str]]:
    """module -> mutant name -> status."""
    found = {}
    for meta in sorted((root / "mutants").rglob("*.py.meta")):
        module = str(meta.relative_to(root / "mutants")).removesuffix(".py.meta")
        codes = json.loads(meta.read_text())["exit_code_by_key"]
        found[module.replace("/", ".")] = {name: status(code) for name, code in codes.items()}
    return found


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--survivors", action="store_true", help="list every survivor")
    args = parser.parse_args()
    found = results(ROOT)
    if not found:
        raise SystemExit("no mutmut results: run .venv/bin/mutmut run first")
    print("| module | mutants | killed | survived | no tests | timeout | score |")
    print("|---|---|---|---|---|---|---|")
    totals = Counter()
    for module, mutants in found.items():
        counts = Counter(mutants.values())
        totals.update(counts)
        judged = counts["killed"] + counts["survived"] + counts["no tests"]
        score = f"{100 * counts['killed'] / judged:.0f} %" if judged else "-"
        print(f"| `{module}` | {len(mutants)} | {counts['killed']} | {counts['survived']} | "
              f"{counts['no tests']} | {counts['timeout']} | {score} |")
    judged = totals["killed"] + totals["survived"] + totals["no tests"]
    print(f"| all | {sum(totals.values())} | {totals['killed']} | {totals['survived']} | "
          f"{totals['no tests']} | {totals['timeout']} | "
          f"{100 * totals['killed'] / max(judged, 1):.0f} % |")
    if args.survivors:
        for module, mutants in found.items():
            names = [n for n, s in mutants.items() if s in ("survived", "no tests")]
            if names:
                print(f"\n{module}: {len(names)}")
                print("\n".join(f"  {name} ({mutants[name]})" for name in names))


if __name__ == "__main__":
    main()
