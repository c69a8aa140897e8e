"""The reports' charts: catch rates with their 95 % intervals and n, the paper's beside them.

Many entries get horizontal bars (labels stay readable), a sweep over numbers gets a line
per pipeline, a sweep over categories gets bars; every chart names its n and draws the
paper's 20-throw points with their own Wilson interval. Matplotlib is imported only here.
"""

from __future__ import annotations

import io

from drake_catch.experiments.overrides import NAMED_PARAMETERS
from drake_catch.experiments.pipelines import PAPER_CATCH_RATE, PAPER_THROWS
from drake_catch.experiments.statistics import wilson_interval
from drake_catch.scenario.reference import split_unit

INTERVAL_NOTE = "95 % Wilson intervals"


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _png(figure) -> bytes:
    plt = _pyplot()
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=110, bbox_inches="tight")
    plt.close(figure)
    return buffer.getvalue()


def _percent_and_error(summary: dict) -> tuple[float, float, float]:
    rate = summary["catch_rate"]
    low, high = summary["catch_rate_95"]
    return 100 * rate, 100 * (rate - low), 100 * (high - rate)


def paper_point(pipeline: str) -> tuple[float, float, float] | None:
    """The paper's catch rate of a pipeline [%] and its interval's arms, from 20 throws."""
    if pipeline not in PAPER_CATCH_RATE:
        return None
    caught = round(PAPER_CATCH_RATE[pipeline] * PAPER_THROWS)
    low, high = wilson_interval(caught, PAPER_THROWS)
    rate = caught / PAPER_THROWS
    return 100 * rate, 100 * (rate - low), 100 * (high - rate)


def key_label(param: str) -> str:
    """A swept key in words with its unit: `latency_s` -> 'latency [s]'."""
    stem, unit = split_unit(param.rsplit(".", 1)[-1])
    return stem.replace("_", " ") + (f" [{unit}]" if unit else "")


def parameter_label(param: str) -> str:
    """A sweep's axis label: the named parameter's description, or the key with its unit."""
    if param in NAMED_PARAMETERS:
        named = NAMED_PARAMETERS[param]
        unit = "" if named.unit in ("", "x") else f" [{named.unit}]"
        return f"{named.description.split(' (')[0]}{unit}"
    return key_label(param)


def catch_rate_figure(by_name: dict[str, dict], by_distance: dict[tuple, dict],
                      paper_pipeline: dict[str, str], by: str) -> bytes:
    """Horizontal bars, one per entry (first on top): both distances, each distance's dot."""
    plt = _pyplot()
    names = list(by_name)
    distances = sorted({d for _, d in by_distance})
    figure, axes = plt.subplots(figsize=(8.0, 1.6 + 0.42 * len(names)))
    rows = range(len(names))
    rates = [_percent_and_error(by_name[n]) for n in names]
    axes.barh([i - 0.1 for i in rows], [r[0] for r in rates],
              xerr=[[r[1] for r in rates], [r[2] for r in rates]], height=0.55,
              color="#4c72b0", capsize=3, label="both distances")
    for distance, marker in zip(distances, ("o", "s", "^", "v")):
        points = [(i, 100 * by_distance[(n, distance)]["catch_rate"]) for i, n in
                  enumerate(names) if (n, distance) in by_distance]
        axes.scatter([p[1] for p in points], [p[0] - 0.1 for p in points], marker=marker, s=18,
                     color="#dd8452", zorder=4, label=f"{distance:.2f} m")
    paper = [(i, paper_point(paper_pipeline[n])) for i, n in enumerate(names)]
    paper = [(i, p) for i, p in paper if p is not None]
    if paper:
        axes.errorbar([p[0] for _, p in paper], [i + 0.3 for i, _ in paper],
                      xerr=[[p[1] for _, p in paper], [p[2] for _, p in paper]], fmt="D",
                      color="black", capsize=3, markersize=5, zorder=5,
                      label=f"the paper ({PAPER_THROWS} throws)")
    axes.set_yticks(list(rows), names)
    axes.invert_yaxis()
    axes.set_xlim(0, 100)
    axes.set_xlabel(f"caught [%]  (bars: {INTERVAL_NOTE})")
    throws = sorted({by_name[n]["throws"] for n in names})
    n_text = "/".join(str(t) for t in throws)
    axes.set_title(f"Catch rate per {by}, n = {n_text} throws each", pad=24)
    axes.grid(axis="x", alpha=0.3)
    axes.legend(fontsize=8, loc="lower center", bbox_to_anchor=(0.5, 1.0),
                ncol=2 + len(distances), frameon=False)
    return _png(figure)


def _numeric(values: list) -> bool:
    return all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values)


def sweep_figure(param: str, rows: dict[tuple, dict]) -> bytes:
    """Catch rate against the swept value: lines over numbers, bars over categories."""
    plt = _pyplot()
    pipelines = list(dict.fromkeys(p for p, _ in rows))
    values = list(dict.fromkeys(v for _, v in rows))
    throws = sorted({s["throws"] for s in rows.values()})
    figure, axes = plt.subplots(figsize=(7.0, 4.2))
    if _numeric(values):
        for name in pipelines:
            points = sorted((v, s) for (p, v), s in rows.items() if p == name)
            stats = [_percent_and_error(s) for _, s in points]
            axes.errorbar([v for v, _ in points], [s[0] for s in stats],
                          yerr=[[s[1] for s in stats], [s[2] for s in stats]], marker="o",
                          capsize=3, label=name)
        axes.set_xlabel(parameter_label(param))
    else:
        width = 0.8 / len(pipelines)
        for k, name in enumerate(pipelines):
            present = [(i, rows[(name, v)]) for i, v in enumerate(values) if (name, v) in rows]
            stats = [_percent_and_error(s) for _, s in present]
            axes.bar([i + (k - (len(pipelines) - 1) / 2) * width for i, _ in present],
                     [s[0] for s in stats], width,
                     yerr=[[s[1] for s in stats], [s[2] for s in stats]], capsize=3,
                     label=name)
        axes.set_xticks(range(len(values)), [str(v) for v in values])
        axes.set_xlabel(parameter_label(param))
    for name in pipelines:
        point = paper_point(name)
        if point is not None:
            axes.axhspan(point[0] - point[1], point[0] + point[2], color="grey", alpha=0.15,
                         label=f"the paper's {name}, {PAPER_THROWS} throws")
    axes.set_ylabel(f"caught [%]  ({INTERVAL_NOTE})")
    axes.set_ylim(0, 105)
    axes.grid(axis="y", alpha=0.3)
    axes.legend(fontsize=8, loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=3,
                frameon=False)
    axes.set_title(f"Catch rate against {key_label(param)}, "
                   f"n = {'/'.join(map(str, throws))} throws per point", pad=24)
    return _png(figure)


def caption(throws: list[int], paper: bool) -> str:
    """The Markdown line under a chart: n, the interval, and the paper's points."""
    text = (f"n = {'/'.join(map(str, sorted(set(throws))))} throws per bar or point; "
            f"{INTERVAL_NOTE}.")
    if paper:
        text += f" The paper's figures are its {PAPER_THROWS} real throws, with their interval."
    return f"*{text}*"


def budget_figure(rows: list[dict], variants: bool = False) -> bytes:
    """Horizontal bars: each source's cost (variant's change) per pipeline, with intervals."""
    plt = _pyplot()
    pipelines = list(dict.fromkeys(r["pipeline"] for r in rows))
    sources = list(dict.fromkeys(r["source"] for r in rows))
    height = 0.8 / max(1, len(pipelines))
    figure, axes = plt.subplots(figsize=(7.5, 1.0 + 0.32 * len(sources) * len(pipelines)))
    for i, pipeline in enumerate(pipelines):
        mine = {r["source"]: r for r in rows if r["pipeline"] == pipeline and r["throws"]}
        ys = [j + (i - (len(pipelines) - 1) / 2) * height for j, s in enumerate(sources)
              if s in mine]
        found = [mine[s] for s in sources if s in mine]
        costs = [100 * r["cost"] for r in found]
        arms = [[100 * (r["cost"] - r["cost_95"][0]) for r in found],
                [100 * (r["cost_95"][1] - r["cost"]) for r in found]]
        axes.barh(ys, costs, height=height, xerr=arms, capsize=2, label=pipeline)
    axes.axvline(0.0, color="black", linewidth=0.8)
    axes.set_yticks(range(len(sources)), sources if variants else [f"{s} off" for s in sources])
    axes.invert_yaxis()
    throws = sorted({r["throws"] for r in rows if r["throws"]})
    axes.set_xlabel("catch rate with the variant minus as given [points]" if variants else
                    "catch rate without the source minus with it [points]")
    title = "Variants" if variants else "Error budget"
    axes.set_title(f"{title}: n = {', '.join(map(str, throws))} paired throws per bar; "
                   "95 % Newcombe intervals", fontsize=9)
    axes.legend(fontsize=8, loc="best")
    axes.grid(axis="x", alpha=0.3)
    return _png(figure)

