"""The code base stays ruff clean (ruff is part of the test extras), and its packaging
metadata current."""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_ruff_clean():
    result = subprocess.run([sys.executable, "-m", "ruff", "check", str(ROOT)],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


def test_the_licence_is_an_spdx_expression_with_its_text():
    # A table (`license = {text = ...}`) is deprecated by setuptools >= 77 and makes the
    # install print a warning of our own making.
    import tomllib

    project = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert project["project"]["license"] == "BSD-3-Clause"
    assert "BSD 3-Clause License" in (ROOT / "LICENSE").read_text()
    assert any(r.startswith("setuptools>=77") for r in project["build-system"]["requires"])


def _imported_modules(path: Path) -> set[str]:
    """The top-level names a Python file imports (`import a.b`, `from a.b import c`)."""
    import ast

    modules = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            modules.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            modules.add(node.module)
    return modules


def test_test_modules_share_helpers_not_each_other():
    # Shared helpers live in tests/*.py modules that are not test modules (and in
    # conftest.py for fixtures, which pytest loads itself); benchmarks are scripts.
    tests = ROOT / "tests"
    test_modules = {path.stem for path in tests.glob("test_*.py")}
    offenders = {}
    for path in sorted(tests.glob("*.py")):
        bad = sorted(module for module in _imported_modules(path)
                     if module.split(".")[0] == "benchmarks" or module == "conftest"
                     or module.removeprefix("tests.") in test_modules | {"conftest"})
        if bad:
            offenders[path.name] = bad
    assert offenders == {}
