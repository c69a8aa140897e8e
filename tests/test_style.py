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
