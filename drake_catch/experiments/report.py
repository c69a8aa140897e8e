"""An experiment's report, rebuilt from its manifest and records alone (no simulation).

Writes `summary.json` (every number), `report.md` (tables, figures, and what made them:
scenario, seed block, version) and the figures as PNG, each file atomically.
"""

from __future__ import annotations

import json
from collections import Counter
from pathlib import Path

from drake_catch.experiments.budget_report import (
    budget_lines,
    budget_rows,
    pipeline_pair_lines,
    pipeline_pair_rows,
)
from drake_catch.experiments.figures import (
    budget_figure,
    caption,
    catch_rate_figure,
    paper_point,
    sweep_figure,
)
from drake_catch.experiments.journal import Journal, JournalError
from drake_catch.experiments.manifest import RECORDS, read_manifest
from drake_catch.experiments.pipelines import PAPER_CATCH_RATE, PAPER_CATCH_RATE_TEXT
from drake_catch.experiments.plans import plan_jobs
from drake_catch.experiments.playback_choice import planned_pages
from drake_catch.experiments.statistics import (
    group,
    paired_comparisons,
    safety_summary,
    summarise,
)
from drake_catch.experiments.verification import VERIFICATION, same_throw
from drake_catch.files import write_bytes_atomically, write_text_atomically
from drake_catch.scenario import scenario_from_text
from drake_catch.seeds import block_name

PAPER_TOF_S = {5.12: (0.815, 0.974, 1.062), 6.70: (1.135, 1.206, 1.292)}
PAPER_LATENCY_MS = (128, 176)
PLAYBACKS = "playbacks"


class ReportError(ValueError):
    """A folder that cannot be reported on; the message is one line."""


def _pct(value) -> str:
    return "-" if value is None else f"{100 * value:.0f} %"


def _cm(value) -> str:
    return "-" if value is None else f"{100 * value:.1f}"


def _rate(summary: dict) -> str:
    low, high = summary["catch_rate_95"]
    return (f"{summary['caught']}/{summary['throws']} ({_pct(summary['catch_rate'])}, "
            f"{100 * low:.0f}-{100 * high:.0f} %)")


def load_results(folder: Path) -> tuple[dict, list[dict], int]:
    """The manifest, the planned throws' records (plan order) and how many are missing."""
    folder = Path(folder)
    manifest = read_manifest(folder)
    if manifest is None:
        raise ReportError(f"{folder}: no experiment.json; not an experiment folder")
    try:
        stored = {r["job"]: r for r in Journal(folder / RECORDS).load()}
    except JournalError as error:
        raise ReportError(str(error)) from None
    jobs = plan_jobs(manifest)
    records = [stored[job.key] for job in jobs if job.key in stored]
    return manifest, records, len(jobs) - len(records)


def _header(manifest: dict, records: list[dict], missing: int) -> list[str]:
    seeds = sorted({r["seed"] for r in records})
    blocks = sorted({block_name(s) for s in seeds})
    settings = manifest["settings"]
    lines = [
        f"- drake-catch {manifest['version']}, scenario sha256 "
        f"`{manifest['scenario_sha256'][:16]}`",
        f"- seeds {seeds[0]}-{seeds[-1]} ({', '.join(blocks)} block)" if seeds else "- no seeds",
        f"- {settings['throws']} throws per pipeline and distance"
        + ("" if manifest.get("param") is None else " and value")
        + f"; {len(records)} records" + (f", {missing} not run yet" if missing else ""),
    ]
    errors = sum(r.get("status") == "error" for r in records)
    if errors:
        lines.append(f"- {errors} throws could not be simulated (error records, counted "
                     "as not caught)")
    return lines


def _miss_reasons(records: list[dict]) -> dict[str, int]:
    """Why the misses missed, from their records (first reason that applies)."""
    reasons = {"robot reflex (a Franka limit broken)": 0,
               "no estimate published": 0, "goal never reached": 0,
               "goal reached after the crossing": 0, "final estimate > 7.5 cm off": 0,
               "toy left the basket / fell out": 0, "other": 0}
    for r in records:
        if r["caught"]:
            continue
        if r["outcome"] == "reflex":
            reasons["robot reflex (a Franka limit broken)"] += 1
        elif r.get("final_intercept_xy_m") is None:
            reasons["no estimate published"] += 1
        elif r.get("time_to_goal_s") is None:
            reasons["goal never reached"] += 1
        elif r.get("time_of_flight_s") and r["time_to_goal_s"] > r["time_of_flight_s"]:
            reasons["goal reached after the crossing"] += 1
        elif (r.get("final_intercept_error_m") or 0) > 0.075:
            reasons["final estimate > 7.5 cm off"] += 1
        elif r["outcome"] == "left_basket" or r.get("first_contact_time_s") is not None:
            reasons["toy left the basket / fell out"] += 1
        else:
            reasons["other"] += 1
    return {k: v for k, v in reasons.items() if v}


def _safety_lines(manifest: dict, groups: dict[tuple, list[dict]]) -> list[str]:
    """A table of what Franka's safety layer saw, per group (nothing for old records)."""
    judge = scenario_from_text(manifest["scenario_yaml"]).judge
    thresholds = judge.collision_behavior
    rows = []
    for key, rs in groups.items():
        s = safety_summary(rs, thresholds.upper_torque_thresholds,
                           thresholds.upper_force_thresholds)
        if s is None:
            continue
        within = s["share_catches_within_speed_limit"]
        rows.append(
            f"| {' / '.join(map(str, key))} | {s['reflex']} | {s['violations']} "
            f"({', '.join(f'{k} {v}' for k, v in sorted(s['violations_by_kind'].items())) or '-'})"
            f" | {s['caught_without_violation']} | "
            f"{s['peak_torque_nm']['p50']:.0f} / {s['peak_torque_nm']['p95']:.0f} | "
            f"{s['peak_torque_ratio']['p50']:.2f} / {s['peak_torque_ratio']['p95']:.2f} | "
            f"{s['peak_force_n']['p50']:.0f} / {s['peak_force_n']['p95']:.0f} | "
            f"{s['peak_force_ratio']['p50']:.2f} / {s['peak_force_ratio']['p95']:.2f} | "
            f"{_pct(within)} | "
            + " / ".join(str(n) for n in s["caught_within_scaled_thresholds"].values()) + " |")
    if not rows:
        return []
    state = _safety_state(judge.robot_safety)
    if manifest["kind"] == "compare":  # entries may differ in it
        states = {e["label"]: scenario_from_text(e["scenario_yaml"]).judge.robot_safety
                  for e in manifest["settings"]["entries"]}
        if len(set(states.values())) > 1:
            state = "per entry: " + "; ".join(
                f"{label} {'on' if on else 'off'}" for label, on in states.items()) + (
                " (on: a violation ends the throw as reflex; off: it is recorded)")
    return ["", "### Franka's safety layer", "",
            f"judge.robot_safety {state}. Upper thresholds: joint torque "
            f"{'/'.join(f'{v:g}' for v in thresholds.upper_torque_thresholds)} N m, "
            f"wrench {'/'.join(f'{v:g}' for v in thresholds.upper_force_thresholds)} N, N m. "
            "Peaks are over the throw (up to the reflex when the safety layer is on); a ratio "
            "is the largest peak over its threshold.",
            "", "| group | reflex | violations (first, by kind) | caught without violation | "
            "peak external torque p50 / p95 [N m] | over threshold p50 / p95 | peak external "
            "force p50 / p95 [N] | over threshold p50 / p95 | catches within joint speed "
            "limits | catches within 2x / 3x / 5x the thresholds |",
            "|---|---|---|---|---|---|---|---|---|---|", *rows]


def _safety_state(on: bool) -> str:
    return ("on: a violation ends the throw as reflex" if on else
            "off: violations are recorded, the throw goes on")


def _catch_rate_sections(manifest, records, by: str = "pipeline",
                         paper_pipeline: dict[str, str] | None = None
                         ) -> tuple[dict, list[str], dict[str, bytes]]:
    """Catch rates per pipeline (or per compared entry: `by`="entry"), per distance."""
    names = manifest["settings"]["pipelines"]
    paper_pipeline = paper_pipeline or {name: name for name in names}
    by_name = {p: summarise(rs) for (p,), rs in group(records, by).items()}
    by_name = {p: by_name[p] for p in names if p in by_name}
    by_distance = {k: summarise(rs) for k, rs in group(records, by, "distance_m").items()}
    lines = ["", f"| {by} | distance | caught (rate, 95 % interval) | paper | caught / floor "
             "/ left basket / timeout / error | miss p50 / p95 [cm] | final estimate error "
             "p50 / p95 [cm] | no estimate | goal after crossing |",
             "|---|---|---|---|---|---|---|---|---|"]
    for name, total in by_name.items():
        rows = [(d, by_distance[(n, d)]) for (n, d) in sorted(by_distance) if n == name]
        for distance, s in [*rows, ("both", total)]:
            o = s["outcomes"]
            paper = (PAPER_CATCH_RATE_TEXT.get(paper_pipeline[name], "-")
                     if distance == "both" else "")
            label = distance if distance == "both" else f"{distance:.2f} m"
            lines.append(
                f"| {name} | {label} | {_rate(s)} | {paper} | {o['caught']} / {o['floor']} / "
                f"{o['left_basket']} / {o['timeout']} / {o['error']} | "
                f"{_cm(s['miss_distance_m']['p50'])} / {_cm(s['miss_distance_m']['p95'])} | "
                f"{_cm(s['final_estimate_error_m']['p50'])} / "
                f"{_cm(s['final_estimate_error_m']['p95'])} | {_pct(s['share_no_estimate'])} |"
                f" {_pct(s['share_goal_after_crossing'])} |")
    lines += _safety_lines(manifest, group(records, by))
    paper_shown = any(paper_point(paper_pipeline[n]) for n in by_name)
    lines += ["", f"![catch rate per {by}](catch_rate.png)", "",
              caption([s["throws"] for s in by_name.values()], paper_shown), "",
              "### Why the misses missed",
              "", "First reason that applies, from each missed throw's record:", ""]
    for name in by_name:
        reasons = _miss_reasons([r for r in records if r[by] == name])
        text = ", ".join(f"{k}: {v}" for k, v in reasons.items()) or "no misses"
        seeds = by_name[name]["seeds_missed"]
        shown = ", ".join(map(str, seeds[:12])) + (" ..." if len(seeds) > 12 else "")
        lines.append(f"- **{name}**: {text}" + (f" (seeds {shown})" if seeds else ""))
    summary = {"pipelines": by_name,
               "per_distance": {f"{p}@{d:.2f}": s for (p, d), s in by_distance.items()}}
    figure = catch_rate_figure(by_name, by_distance, {n: paper_pipeline[n] for n in by_name}, by)
    return summary, lines, {"catch_rate.png": figure}


def _compare_sections(manifest, records) -> tuple[dict, list[str], dict[str, bytes]]:
    """The entries' catch rates, where each came from, and every pair's sign test."""
    entries = manifest["settings"]["entries"]
    paper_pipeline = {e["label"]: e["pipeline"] for e in entries}
    summary, lines, figures = _catch_rate_sections(manifest, records, "entry", paper_pipeline)
    lines += ["", "### The entries", "",
              "| entry | pipeline | scenario (sha256) | weights (sha256) | records |",
              "|---|---|---|---|---|"]
    for e in entries:
        mine = [r for r in records if r["entry"] == e["label"]]
        sources = Counter(r.get("reused_from") or f"simulated here (drake-catch "
                          f"{r.get('version', '?')})" for r in mine)
        weights = ", ".join(f"{k} `{v[:12]}`" for k, v in e["weights_sha256"].items()) or "-"
        lines.append(f"| {e['label']} | {e['pipeline']} | {e['scenario_file']} "
                     f"(`{e['scenario_sha256'][:12]}`) | {weights} | "
                     + "; ".join(f"{n} {s}" for s, n in sources.items()) + " |")
    verification = _verification(manifest, records)
    if verification:
        lines += ["", "Reused records are taken from a run only where it simulated the "
                  "entry's pipeline in the same scenario (today's defaults over its stored "
                  "one; weights files of networks the pipeline does not load aside), and "
                  "only after today's code re-simulated the first "
                  f"{manifest['settings']['verify']} of them per entry and reproduced them "
                  "(caught or not, and the throw, flight, sensor counts, final estimate "
                  "and goal time within 5 % + 0.005 of the stored ones; what follows the "
                  "first contact is chaotic and not compared). "
                  "Reproduced / re-simulated: " + "; ".join(
                      f"{label} {ok}/{n}" for label, (ok, n) in verification.items()) + "."]
    summary["verification"] = {k: {"reproduced": v[0], "checked": v[1]}
                               for k, v in verification.items()}
    labels = [e["label"] for e in entries]
    budget = manifest["settings"].get("budget")
    if budget:  # each source against its baseline, not every entry against every other
        rows = budget_rows(budget, records)
        summary["budget"] = rows
        for variants, name in ((False, "budget.png"), (True, "variants.png")):
            if mine := [r for r in rows if r["variant"] == variants]:
                figures[name] = budget_figure(mine, variants)
        lines += budget_lines(rows)
        if len(budget["pipelines"]) > 1:
            pairs = pipeline_pair_rows(budget, records)
            summary["pipeline_pairs"] = pairs
            lines += pipeline_pair_lines(pairs)
        lines += _budget_scenario_lines(entries[0])
        return summary, lines, figures
    pairs = paired_comparisons(records, labels)
    lines += ["", "### Throw by throw (sign tests)", "",
              "Row against column on the same throws: throws the row caught and the column "
              "missed / the other way round, and the exact two-sided sign test's p on those "
              "discordant throws.", "", "| | " + " | ".join(labels) + " |",
              "|---|" + "---|" * len(labels)]
    for a in labels:
        cells = []
        for b in labels:
            p = pairs.get((a, b))
            cells.append("" if p is None else
                         f"+{p['only_first']} / -{p['only_second']} ({_p_text(p['p_value'])})")
        lines.append(f"| {a} | " + " | ".join(cells) + " |")
    lines += ["", "### The entries' scenarios", ""]
    for e in entries:
        lines += [f"<details><summary>{e['label']}: {e['scenario_file']}</summary>", "",
                  "```yaml", e["scenario_yaml"].rstrip(), "```", "", "</details>", ""]
    summary["sign_tests"] = [{"first": a, "second": b, **p} for (a, b), p in pairs.items()
                             if labels.index(a) < labels.index(b)]
    return summary, lines, figures


def _budget_scenario_lines(baseline: dict) -> list[str]:
    """A budget's scenario once: every entry is it with one source's keys set."""
    return ["", "### The scenario", "",
            f"Every entry runs {baseline['scenario_file']}, the entries with a source off "
            "(or a variant) with the keys above set on it.", "",
            f"<details><summary>{baseline['scenario_file']}</summary>", "", "```yaml",
            baseline["scenario_yaml"].rstrip(), "```", "", "</details>", ""]


def _p_text(p: float) -> str:
    return "p < 1e-6" if p < 1e-6 else f"p = {p:.2g}"


def _verification(manifest, records) -> dict[str, tuple[int, int]]:
    """Per entry with reused records: re-simulated throws that reproduced them / checked."""
    path = Path(manifest.get("folder", "")) / VERIFICATION
    if not path.is_file():
        return {}
    stored = {r["job"]: r for r in records if r.get("reused_from")}
    result: dict[str, list[int]] = {}
    for record in Journal(path).load():
        original = stored.get(record["job"])
        if original is None:
            continue
        counts = result.setdefault(original["entry"], [0, 0])
        counts[0] += not same_throw(original, record)
        counts[1] += 1
    return {label: (ok, n) for label, (ok, n) in result.items()}


def _tof_sections(manifest, records) -> tuple[dict, list[str], dict[str, bytes]]:
    lines = ["", "| distance | throws | min | median | max | paper min / median / max |",
             "|---|---|---|---|---|---|"]
    rows = {}
    for (distance,), rs in sorted(group(records, "distance_m").items()):
        tof = summarise(rs)["time_of_flight_s"]
        paper = PAPER_TOF_S.get(round(distance, 2))
        paper_text = "-" if paper is None else " / ".join(f"{1000 * v:.0f} ms" for v in paper)
        rows[f"{distance:.2f}"] = {**tof, "throws": len(rs), "paper": paper}
        lines.append(f"| {distance:.2f} m | {len(rs)} | {1000 * tof['min']:.0f} ms | "
                     f"{1000 * tof['p50']:.0f} ms | {1000 * tof['max']:.0f} ms | {paper_text} |")
    lines += ["", "Time of flight: release to the interception plane (Z = -0.4 m), as the "
              "judge measures it (a toy stopped at the basket's lip: its free flight "
              "continued). The thrower draws its flight time from the paper's Table I, "
              "so this checks the drag flight and the launch solver against it."]
    return {"time_of_flight_s": rows}, lines, {}


def _sweep_sections(manifest, records) -> tuple[dict, list[str], dict[str, bytes]]:
    param = manifest["param"]
    rows = {(p, v): summarise(rs) for (p, v), rs in group(records, "pipeline", "value").items()}
    values = list(dict.fromkeys(v for _, v in rows))
    pipelines = list(dict.fromkeys(p for p, _ in rows))
    lines = ["", f"| {param} | " + " | ".join(pipelines) + " |",
             "|---|" + "---|" * len(pipelines)]
    for value in values:
        cells = [_rate(rows[(p, value)]) if (p, value) in rows else "-" for p in pipelines]
        lines.append(f"| {value} | " + " | ".join(cells) + " |")
    lines += ["", "Final estimate error, median [cm]:", "",
              f"| {param} | " + " | ".join(pipelines) + " |", "|---|" + "---|" * len(pipelines)]
    for value in values:
        cells = [_cm(rows[(p, value)]["final_estimate_error_m"]["p50"])
                 if (p, value) in rows else "-" for p in pipelines]
        lines.append(f"| {value} | " + " | ".join(cells) + " |")
    lines += _safety_lines(manifest, group(records, "pipeline", "value"))
    crossings = {}
    for name in pipelines:
        if name not in PAPER_CATCH_RATE:
            continue
        points = sorted((v, rows[(name, v)]["catch_rate"]) for v in values if (name, v) in rows
                        and isinstance(v, (int, float)) and not isinstance(v, bool))
        if len(points) < 2:
            continue  # not a numeric sweep: nothing to interpolate
        crossings[name] = crossing_values(points, PAPER_CATCH_RATE[name])
        paper = PAPER_CATCH_RATE_TEXT[name]
        if crossings[name]:
            where = ", ".join(f"{param} = {v:.3g}" for v in crossings[name])
            text = (f"{name} reaches the paper's {paper} at {where} (linear interpolation "
                    "between swept values).")
        else:
            text = f"{name} does not reach the paper's {paper} within the swept values."
        lines += ["", text]
    figure = f"sweep_{param.replace('.', '_')}.png"
    lines += ["", f"![catch rate against {param}]({figure})", "",
              caption([s["throws"] for s in rows.values()],
                      any(paper_point(p) for p in pipelines))]
    summary = {"param": param, "paper_rate_reached_at": crossings,
               "rows": [{"pipeline": p, "value": v, **s} for (p, v), s in rows.items()]}
    return summary, lines, {figure: sweep_figure(param, rows)}


def crossing_values(points: list[tuple[float, float]], level: float) -> list[float]:
    """Where a piecewise-linear curve through `points` (sorted by x) reaches `level`."""
    found = []
    for (x0, y0), (x1, y1) in zip(points, points[1:]):
        if y0 == level:
            found.append(x0)
        elif (y0 - level) * (y1 - level) < 0:
            found.append(x0 + (level - y0) * (x1 - x0) / (y1 - y0))
    if points and points[-1][1] == level:
        found.append(points[-1][0])
    return found


_SECTIONS = {"catch-rate": ("Catch rate (the paper's section V.B)", _catch_rate_sections),
             "tof": ("Time of flight (the paper's Table I)", _tof_sections),
             "sweep": ("Catch rate against one parameter", _sweep_sections),
             "compare": ("Catch rate of compared entries on the same throws",
                         _compare_sections)}


def build_report(folder: Path) -> dict:
    """Writes summary.json, report.md and the figures; returns the summary."""
    folder = Path(folder)
    manifest, records, missing = load_results(folder)
    kind = manifest["kind"]
    if kind == "latency":
        raise ReportError(f"{folder}: a latency experiment's report is written as it runs")
    if not records:
        raise ReportError(f"{folder}: no records yet; run the experiment first")
    title, sections = _SECTIONS[kind]
    summary, body, figures = sections({**manifest, "folder": str(folder)}, records)
    summary = {"kind": kind, "version": manifest["version"],
               "scenario_sha256": manifest["scenario_sha256"], "settings": manifest["settings"],
               "records": len(records), "missing": missing, **summary}
    lines = [f"# {title}", "", *_header(manifest, records, missing), *body]
    pages = planned_pages(manifest, records) if kind != "compare" else []
    if (folder / PLAYBACKS).is_dir():  # pages written since, e.g. by --per-outcome
        pages += sorted(p.name for p in (folder / PLAYBACKS).glob("*.html") if p.name not in pages)
    if pages:
        lines += ["", "## Playbacks", "",
                  "Meshcat recordings of these throws, re-simulated from their seeds. HTML is "
                  "not committed: `drake-catch experiment playbacks DIR`, DIR this report's "
                  "folder, writes them again.",
                  ""] + [f"- [{Path(p).stem}]({PLAYBACKS}/{p})" for p in pages]
    scenario = scenario_from_text(manifest["scenario_yaml"])
    lines += ["", "## Made by", "", f"drake-catch {manifest['version']}'s command line, as run:",
              "", f"`drake-catch {manifest.get('command', '')}`".rstrip()]
    if kind != "compare":  # a comparison lists its entries' scenarios above
        lines += ["", f"Scenario (seed {scenario.seed} unused: each throw has its own), "
                  "the defaults with the file's values over them:", "", "```yaml",
                  manifest["scenario_yaml"].rstrip(), "```"]
    lines.append("")
    for name, data in figures.items():
        write_bytes_atomically(folder / name, data)
    write_text_atomically(folder / "summary.json", json.dumps(summary, indent=1) + "\n")
    write_text_atomically(folder / "report.md", "\n".join(lines))
    return summary


def print_summary(kind: str, summary: dict) -> None:
    """The summary's headline lines on stdout: catch rates, times of flight or a sweep."""
    if kind == "catch-rate":
        for name, s in summary["pipelines"].items():
            low, high = s["catch_rate_95"]
            print(f"{name:17s} caught {s['caught']}/{s['throws']} "
                  f"({100 * s['catch_rate']:.0f} %, 95 % interval {100 * low:.0f}-"
                  f"{100 * high:.0f} %)")
        for row in summary.get("budget", []):
            if row["throws"]:
                low, high = row["cost_95"]
                verb = "changes it" if row.get("variant") else "costs"
                print(f"{row['pipeline']}: {row['source']} {verb} {100 * row['cost']:+.1f} "
                      f"points (95 % {100 * low:+.1f} to {100 * high:+.1f}) on "
                      f"{row['throws']} throws")
    elif kind == "tof":
        for distance, row in summary["time_of_flight_s"].items():
            print(f"{distance} m: time of flight min/median/max {row['min']:.3f}/"
                  f"{row['p50']:.3f}/{row['max']:.3f} s over {row['throws']} throws")
    elif kind == "sweep":
        for row in summary["rows"]:
            print(f"{summary['param']} = {row['value']!s:8s} {row['pipeline']:17s} caught "
                  f"{row['caught']}/{row['throws']}")
