"""`drake-catch diagram`: the built cell as two pictures a person reads at 100 %.

`catching_cell.svg` is Drake's own Graphviz of the diagram, top to bottom, with the plant
split into its inputs and its outputs (Drake's `plant/split` option), the ports nothing is
wired to left out and the classes named without their module path. `data_flow.svg` is the
small one: each system a box in its package's layer (world, sensors, perception,
prediction, control, judge), an arrow where one feeds another.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

from drake_catch.arguments import UsageError, check_writable_folder
from drake_catch.cell import build_cell
from drake_catch.commands.parsing import apply_pipeline_flags, scenario_from
from drake_catch.registry import PREDICTORS, localizer_choices

GRAPHVIZ_OPTIONS = {"plant/split": "I/O"}
NODE = re.compile(r"(\w+) \[shape=none, border=0, label=<(.*?)>\];", re.S)
EDGE_END = re.compile(r"(\w+):([uy]\d+)")
SPLIT_CELL = re.compile(r'<TD [^>]*ROWSPAN="\d+">\s*<FONT COLOR="cadetblue">\(split\)</FONT>'
                        r"\s*</TD>\s*")
PORT_CELL = re.compile(r'<TD PORT="([uy]\d+)"[^>]*>.*?</TD>', re.S)
EMPTY_CELL = '<TD BORDER="0"></TD>'
EMPTY_ROW = re.compile(r"<TR>\s*(?:" + re.escape(EMPTY_CELL) + r"\s*)+</TR>\s*")
MODULE_PATH = re.compile(r"<B>drake_catch\.[\w.]*\.(\w+)</B>")
# Drake's own systems, by class, in the layer of the package that adds them.
DRAKE_SYSTEM_LAYERS = {"MultibodyPlant": "world", "SceneGraph": "world",
                       "MultibodyPositionToGeometryPose": "sensors", "RgbdSensor": "sensors",
                       "InverseDynamicsController": "control", "Saturation": "control"}
LAYER_ORDER = ("world", "sensors", "perception", "prediction", "control", "judge")


def prune_unconnected_ports(dot: str) -> str:
    """Drake's DOT without the port rows no edge touches (most of the plant's ~46)."""
    edges = "\n".join(line for line in dot.splitlines() if "->" in line)
    used = set(EDGE_END.findall(edges))

    def prune(node: re.Match) -> str:
        name, body = node.group(1), SPLIT_CELL.sub("", node.group(2))
        body = PORT_CELL.sub(lambda cell: cell.group(0) if (name, cell.group(1)) in used
                             else EMPTY_CELL, body)
        return f"{name} [shape=none, border=0, label=<{EMPTY_ROW.sub('', body)}>];"
    return NODE.sub(prune, dot)


def wiring_dot(diagram) -> str:
    """The diagram's wiring: split plant, unconnected ports pruned, top to bottom."""
    dot = diagram.GetGraphvizString(max_depth=1, options=GRAPHVIZ_OPTIONS)
    dot = prune_unconnected_ports(dot).replace("rankdir=LR", "rankdir=TB", 1)
    return MODULE_PATH.sub(r"<B>\1</B>", dot)


def system_layer(system) -> str:
    """The package layer a system belongs to: its module's, or Drake's class's."""
    module = type(system).__module__
    if module.startswith("drake_catch."):
        layer = module.split(".")[1]
        return layer if layer in LAYER_ORDER else "world"
    return DRAKE_SYSTEM_LAYERS.get(type(system).__name__, "world")


def data_flow_dot(diagram) -> str:
    """Systems as boxes in their layers' clusters, one arrow per pair of wired systems."""
    systems = diagram.GetSystems()
    layers = {system.get_name(): system_layer(system) for system in systems}
    pairs = []
    for (to_system, _), (from_system, _) in diagram.connection_map().items():
        pair = (from_system.get_name(), to_system.get_name())
        if pair[0] != pair[1] and pair not in pairs:
            pairs.append(pair)
    lines = ["digraph data_flow {", "rankdir=TB; newrank=true; nodesep=0.25; ranksep=0.35;",
             'node [shape=box, style="rounded,filled", fillcolor=white, fontsize=11];',
             "edge [color=grey30, arrowsize=0.6];"]
    for layer in LAYER_ORDER:
        members = [name for name, of in layers.items() if of == layer]
        if members:
            lines += [f"subgraph cluster_{layer} {{", f'label="{layer}"; style=rounded; '
                      'color=grey60; fontsize=12;', *(f'"{m}";' for m in members), "}"]
    lines += [f'"{a}" -> "{b}";' for a, b in pairs]
    return "\n".join(lines) + "\n}\n"


def add_command(commands) -> None:
    """Adds `diagram` to the CLI's sub-parsers."""
    diagram = commands.add_parser("diagram", help=(
        "write the cell's wiring (catching_cell.svg) and its data flow (data_flow.svg) "
        "with Graphviz"))
    diagram.add_argument("--scenario", type=Path, help="scenario YAML (defaults built in)")
    diagram.add_argument("--predictor", choices=PREDICTORS.names(), help="as for simulate")
    diagram.add_argument("--localizer", choices=localizer_choices(), help="as for simulate")
    diagram.add_argument("--localizer-weights", type=Path, help="as for simulate")
    diagram.add_argument("--predictor-weights", type=Path, help="as for simulate")
    diagram.add_argument("--out", type=Path, default=Path("diagrams"),
                         help="output folder (default diagrams/)")


def run_diagram(args) -> int:
    """`diagram`: both pictures, as .dot and .svg, in the --out folder."""
    scenario = scenario_from(args.scenario)
    apply_pipeline_flags(scenario, args)
    check_writable_folder(args.out, "--out")
    dot = shutil.which("dot")
    if dot is None:
        raise UsageError("Graphviz 'dot' not found: install it (apt-get install graphviz)")
    diagram = build_cell(scenario).diagram
    for stem, text in (("catching_cell", wiring_dot(diagram)),
                       ("data_flow", data_flow_dot(diagram))):
        dot_path = args.out / f"{stem}.dot"
        dot_path.write_text(text)
        subprocess.run([dot, "-Tsvg", str(dot_path), "-o", str(dot_path.with_suffix(".svg"))],
                       check=True)
        print(f"wrote {dot_path} and {dot_path.with_suffix('.svg')}")
    return 0
