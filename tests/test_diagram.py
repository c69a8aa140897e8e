"""`drake-catch diagram`: pictures of the cell that a person reads at 100 % on one screen."""

import re

import numpy as np
import pytest
from PIL import Image

from drake_catch.cell import build_cell
from drake_catch.commands import main
from drake_catch.commands.diagram import (
    data_flow_dot,
    prune_unconnected_ports,
    system_layer,
    wiring_dot,
)
from drake_catch.scenario import Scenario
from tests.browser import screenshot


@pytest.fixture(scope="module")
def paper_cell():
    scenario = Scenario()
    scenario.perception.localizer = "colour"
    scenario.predictor.name = "ekf"
    return build_cell(scenario).diagram


def _edge_ends(dot: str) -> set[tuple[str, str]]:
    edges = "\n".join(line for line in dot.splitlines() if "->" in line)
    return set(re.findall(r"(\w+):([uy]\d+)", edges))


def _port_cells(dot: str) -> set[tuple[str, str]]:
    cells = set()
    for node, body in re.findall(r"(\w+) \[shape=none, border=0, label=<(.*?)>\];", dot, re.S):
        cells |= {(node, port) for port in re.findall(r'PORT="([uy]\d+)"', body)}
    return cells


def test_the_wiring_keeps_every_wired_port_and_only_those(paper_cell):
    raw = paper_cell.GetGraphvizString(max_depth=1, options={"plant/split": "I/O"})
    pruned = wiring_dot(paper_cell)
    assert _edge_ends(pruned) == _edge_ends(raw)  # no wire lost
    assert _port_cells(pruned) == _edge_ends(raw)  # no port without a wire
    assert len(_port_cells(raw)) > len(_port_cells(pruned)) + 40  # the plant's model ports
    assert "s" in pruned and "rankdir=TB" in pruned and "<B>drake_catch." not in pruned
    assert "plant" in pruned and "(split)" not in pruned


def test_pruning_removes_a_row_only_when_both_of_its_ports_are_idle():
    dot = ('digraph g {\na [shape=none, border=0, label=<<TABLE>\n<TR>\n'
           '<TD PORT="u0" BORDER="1" >in</TD>\n<TD PORT="y0" BORDER="1" >out</TD>\n</TR>\n'
           '<TR>\n<TD PORT="u1" BORDER="1" >idle</TD>\n<TD PORT="y1" BORDER="1" >idle</TD>\n'
           '</TR>\n</TABLE>\n>];\nb [shape=none, border=0, label=<<TABLE>\n<TR>\n'
           '<TD PORT="u0" BORDER="1" >x</TD>\n</TR>\n</TABLE>\n>];\na:y0:e -> b:u0:w\n}\n')
    pruned = prune_unconnected_ports(dot)
    assert ">out<" in pruned and ">x<" in pruned and "idle" not in pruned
    assert ">in<" not in pruned and '<TD BORDER="0"></TD>' in pruned  # kept row, blank cell


def test_the_data_flow_puts_each_system_in_its_layer(paper_cell):
    layers = {s.get_name(): system_layer(s) for s in paper_cell.GetSystems()}
    assert layers["colour_filter"] == "perception" and layers["radar"] == "sensors"
    assert layers["ekf_predictor"] == "prediction" and layers["catch_judge"] == "judge"
    assert layers["plant"] == "world" and layers["differential_ik"] == "control"
    dot = data_flow_dot(paper_cell)
    assert '"colour_filter" -> "track";' in dot and '"track" -> "ekf_predictor";' in dot
    assert dot.index("cluster_world") < dot.index("cluster_perception") < dot.index(
        "cluster_control")


def _drawn_width_px(shot) -> int:
    pixels = np.asarray(Image.open(shot).convert("L"))
    columns = np.flatnonzero((pixels < 200).any(axis=0))
    return int(columns.max()) + 1 if columns.size else 0


@pytest.mark.browser
@pytest.mark.needs("dot", "chromium")
def test_both_pictures_fit_a_screen_at_100_percent_in_chromium(tmp_path):
    out = tmp_path / "diagrams"
    assert main(["diagram", "--out", str(out), "--localizer", "colour",
                 "--predictor", "ekf"]) == 0
    for stem, least_px in (("catching_cell", 1000), ("data_flow", 500)):
        page = tmp_path / f"{stem}.html"
        page.write_text(f'<html><body style="margin:0;background:white;overflow:hidden">'
                        f'<img src="diagrams/{stem}.svg"></body></html>')
        shot = tmp_path / f"{stem}.png"
        failure = screenshot(page, shot, tmp_path, window=(2400, 1000))
        assert failure is None, failure
        width = _drawn_width_px(shot)
        assert least_px < width < 2000, (stem, width)
