"""The package as a user installs it: a wheel that carries models/, run from elsewhere.

The wheel is built offline from this checkout (`python -m build --no-isolation`) and
installed without its dependencies into a fresh virtual environment; the test
environment's own site-packages is appended to that environment's path (a `.pth`
line, which adds the folder but runs none of its `.pth` files, so the checkout's
editable drake_catch stays invisible), so drake, torch and the rest need no download.
"""

import json
import os
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest
import setuptools
import tomllib

from tests.behaviour_records import CASES, RECORDS_FILE

pytestmark = pytest.mark.slow  # minutes of simulation: CI's slow stage

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())
SHIPPED_SUFFIXES = (".sdf", ".urdf", ".pt", ".xml")


def test_the_listed_packages_are_the_tree():
    listed = sorted(PYPROJECT["tool"]["setuptools"]["packages"])
    found = sorted(setuptools.find_packages(str(ROOT), include=["drake_catch*"]))
    assert listed == sorted([*found, "drake_catch.models"])


def test_the_weights_in_git_stay_under_20_mb():
    weights = [p for p in (ROOT / "models").glob("*.pt") if not p.name.endswith(".checkpoint.pt")]
    assert len(weights) >= 19
    assert sum(p.stat().st_size for p in weights) < 20e6  # 12.5 MB at 0.13.0


def test_the_models_package_has_the_project_version():
    package_xml = (ROOT / "models" / "package.xml").read_text()
    assert f"<version>{PYPROJECT['project']['version']}</version>" in package_xml


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run([sys.executable, "-m", "build", "--wheel", "--no-isolation",
                    "--outdir", str(out), str(ROOT)], check=True, capture_output=True)
    (path,) = out.glob("drake_catch-*.whl")
    return path


def test_the_wheel_carries_every_model_and_weights_file(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    shipped = sorted(p.name for p in (ROOT / "models").iterdir()
                     if p.suffix in SHIPPED_SUFFIXES and not p.name.endswith(".checkpoint.pt"))
    assert len(shipped) >= 25
    missing = [name for name in shipped if f"drake_catch/models/{name}" not in names]
    assert not missing
    assert not any(name.endswith(".py") and "/models/" in name for name in names)


@pytest.fixture(scope="module")
def installed(wheel, tmp_path_factory) -> Path:
    """A fresh virtual environment with the wheel installed (not editable)."""
    venv = tmp_path_factory.mktemp("venv") / "env"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    python = venv / "bin" / "python"
    subprocess.run([str(python), "-m", "pip", "install", "-q", "--no-deps", "--no-index",
                    str(wheel)], check=True, capture_output=True)
    site = subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()"
                           "['purelib'])"], check=True, capture_output=True, text=True)
    dependencies = sysconfig.get_paths()["purelib"]
    (Path(site.stdout.strip()) / "test_dependencies.pth").write_text(dependencies + "\n")
    return venv


def _run(venv: Path, cwd: Path, *argv: str) -> subprocess.CompletedProcess:
    environment = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    return subprocess.run(argv, cwd=cwd, env=environment, capture_output=True, text=True,
                          timeout=600)


def test_the_installed_package_is_the_wheels(installed, tmp_path):
    result = _run(installed, tmp_path, str(installed / "bin" / "python"), "-c",
                  "import drake_catch.assets as a; print(a.__file__); print(a.MODELS_DIR)")
    module, models = result.stdout.split()
    assert Path(module).is_relative_to(installed) and Path(models).is_relative_to(installed)
    assert not Path(models).is_relative_to(ROOT)


RECORDED = json.loads(RECORDS_FILE.read_text())
WHEEL_CASES = [case for case in CASES if case.name in ("cnn_cnn", "cnn_mask_long_predictor")]


@pytest.mark.parametrize("case", WHEEL_CASES, ids=[case.name for case in WHEEL_CASES])
def test_a_throw_from_the_installed_wheel_matches_its_record(installed, tmp_path, case):
    argv = [str(installed / "bin" / "drake-catch"), "simulate", "--seed", str(case.seed),
            "--json"]
    if case.scenario_file:  # a scenario file naming `models/<file>.pt`, run from elsewhere
        argv += ["--scenario", str(ROOT / case.scenario_file)]
    if case.localizer:
        argv += ["--localizer", case.localizer]
    if case.predictor:
        argv += ["--predictor", case.predictor]
    result = _run(installed, tmp_path, *argv)
    assert result.returncode == 0, result.stderr
    (record,) = json.loads(result.stdout)["throws"]
    assert record == RECORDED[case.name]
