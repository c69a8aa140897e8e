"""The package's shape, as its engineers drew it (README, "Architecture"), kept by tests.

The layers are import-linter's contract in pyproject.toml; these tests run it, show it
catches a forbidden import, find no import circle, and keep function-local imports of
drake_catch to the ones that keep torch out of runs that do not need it.
"""

import ast
import inspect
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import grimp
import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "drake_catch"
LINT_IMPORTS = Path(sys.executable).with_name("lint-imports")
# What a function-local import of a drake_catch module may be there for.
HEAVY = ("torch", "ray", "gymnasium", "matplotlib")


def _lint_imports(root: Path) -> subprocess.CompletedProcess:
    environment = {**os.environ, "PYTHONPATH": str(root)}
    return subprocess.run([str(LINT_IMPORTS), "--no-cache"], cwd=root, env=environment,
                          capture_output=True, text=True, timeout=300)


def test_the_layers_contract_is_kept():
    result = _lint_imports(ROOT)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "Contracts: 1 kept, 0 broken." in result.stdout


def test_a_sensor_module_that_imports_the_cell_breaks_the_contract(tmp_path):
    shutil.copytree(PACKAGE, tmp_path / "drake_catch",
                    ignore=shutil.ignore_patterns("__pycache__", "models"))
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    radar = tmp_path / "drake_catch" / "sensors" / "radar.py"
    radar.write_text(radar.read_text() + "\nfrom drake_catch.cell import build_cell  # noqa\n")
    result = _lint_imports(tmp_path)
    assert result.returncode == 1
    assert "drake_catch.sensors is not allowed to import drake_catch.cell" in result.stdout
    assert "drake_catch.sensors.radar -> drake_catch.cell" in result.stdout


def _strongly_connected(graph: grimp.ImportGraph) -> list[set[str]]:
    """Tarjan's strongly connected components of the module graph, larger than one."""
    index, low, stack, on_stack, found = {}, {}, [], set(), []
    counter = [0]

    def visit(module):
        index[module] = low[module] = counter[0]
        counter[0] += 1
        stack.append(module)
        on_stack.add(module)
        for imported in graph.find_modules_directly_imported_by(module):
            if imported not in index:
                visit(imported)
                low[module] = min(low[module], low[imported])
            elif imported in on_stack:
                low[module] = min(low[module], index[imported])
        if low[module] == index[module]:
            component = set()
            while True:
                member = stack.pop()
                on_stack.discard(member)
                component.add(member)
                if member == module:
                    break
            if len(component) > 1:
                found.append(component)

    sys.setrecursionlimit(max(sys.getrecursionlimit(), 10_000))
    for module in sorted(graph.modules):
        if module not in index:
            visit(module)
    return found


def test_no_module_imports_itself_through_others():
    graph = grimp.build_graph("drake_catch", include_external_packages=False)
    assert len(graph.modules) > 100
    assert _strongly_connected(graph) == []


def test_the_circle_finder_finds_a_circle():
    graph = grimp.ImportGraph()
    for module in ("p", "p.a", "p.b", "p.c"):
        graph.add_module(module)
    graph.add_import(importer="p.a", imported="p.b")
    graph.add_import(importer="p.b", imported="p.a")
    graph.add_import(importer="p.c", imported="p.a")
    assert _strongly_connected(graph) == [{"p.a", "p.b"}]


def _local_imports(path: Path):
    """(line number, source line, previous line) of each drake_catch import in a function."""
    lines = path.read_text().splitlines()
    for function in ast.walk(ast.parse("\n".join(lines))):
        if not isinstance(function, (ast.FunctionDef, ast.AsyncFunctionDef)):
            continue
        for node in ast.walk(function):
            names = ([node.module] if isinstance(node, ast.ImportFrom) and node.module else
                     [a.name for a in node.names] if isinstance(node, ast.Import) else [])
            if any(name.startswith("drake_catch") for name in names):
                yield node.lineno, lines[node.lineno - 1], lines[node.lineno - 2]


def test_function_local_imports_only_keep_a_heavy_dependency_out_and_say_so():
    unexplained = []
    for path in sorted(PACKAGE.rglob("*.py")):
        for number, line, previous in _local_imports(path):
            comment = line.partition("#")[2] + previous.partition("#")[2]
            if not any(re.search(rf"\b{name}\b", comment) for name in HEAVY):
                unexplained.append(f"{path.relative_to(ROOT)}:{number}: {line.strip()}")
    assert unexplained == []


def test_the_local_import_check_sees_an_unexplained_one(tmp_path):
    module = tmp_path / "m.py"
    module.write_text("def f():\n    from drake_catch.cell import build_cell\n"
                      "def g():\n    from drake_catch.networks import weights  # torch\n")
    assert [number for number, _, _ in _local_imports(module)] == [2, 4]


def test_build_cell_is_a_short_sequence_of_named_steps_each_in_its_layer():
    from drake_catch import agent, cell, judge, playback
    from drake_catch.control import cell_control
    from drake_catch.perception import cell_perception
    from drake_catch.prediction import cell_predictor
    from drake_catch.sensors import cell_sensors
    from drake_catch.world import cell_world

    steps = [cell.build_cell, cell_control.plan_arm, cell_control.add_arm_control,
             cell_world.add_world, cell_sensors.add_sensors, cell_perception.add_perception,
             cell_predictor.add_predictor, judge.add_judge, agent.add_agent_observation,
             playback.add_playback]
    lengths = {step.__qualname__: len(inspect.getsource(step).splitlines()) for step in steps}
    assert max(lengths.values()) <= 60, lengths
    called = {node.func.id for node in ast.walk(ast.parse(inspect.getsource(cell.build_cell)))
              if isinstance(node, ast.Call) and isinstance(node.func, ast.Name)}
    assert {step.__name__ for step in steps[1:]} <= called


@pytest.mark.parametrize("name", ["CameraConfig", "MultibodyPlantConfig", "Simulator",
                                  "RgbdSensor", "Meshcat"])
def test_no_scenario_class_shadows_a_drake_name(name):
    import drake_catch.scenario as scenario

    assert not hasattr(scenario, name)
