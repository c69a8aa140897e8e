"""`drake-catch experiment ...` and `drake-catch report DIR`: the paper's section V at scale.

Every input is checked, and the output folder claimed, before anything is simulated;
bad input gets one line naming the value and what is allowed, and exit code 2.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from drake_catch.arguments import UsageError, check_writable_folder, whole_number
from drake_catch.experiments.manifest import RECORDS, claim_for_this_command, new_manifest
from drake_catch.experiments.overrides import (
    NAMED_PARAMETERS,
    check_parameter_name,
    parse_value,
    set_parameter,
)
from drake_catch.experiments.pipelines import PIPELINES, apply_pipeline, check_pipeline
from drake_catch.experiments.plans import plan_jobs
from drake_catch.files import write_text_atomically
from drake_catch.scenario import Scenario, ScenarioError, dump_scenario, load_scenario
from drake_catch.seeds import HELD_OUT_START

EXIT_THROW_ERRORS = 1


def _pipeline(text: str) -> str:
    try:
        return check_pipeline(text)
    except ScenarioError as error:
        raise argparse.ArgumentTypeError(str(error)) from None


def _add_common(parser, default_throws: int, pipelines: bool = True,
                default_pipelines=tuple(PIPELINES), one_scenario: bool = True) -> None:
    parser.add_argument("--out", type=Path, required=True, help=(
        "experiment folder: records, report, figures, playbacks (a re-run resumes)"))
    if one_scenario:
        parser.add_argument("--scenario", type=Path, help="scenario YAML (defaults built in)")
    parser.add_argument("--throws", type=whole_number(1), default=default_throws, help=(
        f"throws per pipeline and distance (default {default_throws})"))
    parser.add_argument("--first-seed", type=whole_number(0), default=HELD_OUT_START, help=(
        f"first seed; seed s throws from distance s mod 2 (default {HELD_OUT_START}, the "
        "held-out block; tests and tuning keep below 10000)"))
    if pipelines:
        parser.add_argument("--pipelines", type=_pipeline, nargs="+",
                            default=list(default_pipelines), help=(
                                f"pipelines to compare (default: {' '.join(default_pipelines)})"))
    parser.add_argument("--workers", type=whole_number(1), help=(
        "worker processes (default: the number of cores; with --ray: the cluster's CPUs)"))
    parser.add_argument("--ray", metavar="ADDRESS", help=(
        "run the throws on a Ray cluster: auto (the running one) or HOST:PORT "
        "(needs pip install 'drake-catch[ray]')"))
    if one_scenario:
        parser.add_argument("--playbacks", type=whole_number(0), default=2, help=(
            "HTML playbacks of this many caught and as many missed throws (default 2)"))


def add_commands(commands) -> None:
    """Adds `experiment` and `report` to the CLI's sub-parsers."""
    experiment = commands.add_parser("experiment", help=(
        "run many seeded throws in parallel (resumable) and write a report"))
    kinds = experiment.add_subparsers(dest="experiment_kind", required=True,
                                      parser_class=type(experiment))
    catch_rate = kinds.add_parser("catch-rate", help=(
        "the paper's catching results: every pipeline on the same throws, both distances"))
    _add_common(catch_rate, 10)
    tof = kinds.add_parser("tof", help="the paper's Table I: time of flight per distance")
    _add_common(tof, 100, pipelines=False)
    sweep = kinds.add_parser("sweep", help="catch rate against one scenario parameter")
    _add_common(sweep, 20, default_pipelines=("oracle", "colour+ekf"))
    sweep.add_argument("--param", required=True, help=(
        "a dotted scenario key (camera.exposure_s) or one of "
        f"{', '.join(NAMED_PARAMETERS)}"))
    sweep.add_argument("--values", required=True, nargs="+", help="values to run (YAML)")
    compare = kinds.add_parser("compare", help=(
        "named pipeline + scenario entries on the same throws in one report, reusing "
        "earlier runs' records that today's code reproduces"))
    _add_common(compare, 10, pipelines=False, one_scenario=False)
    compare.add_argument("--entry", nargs=3, action="append", required=True,
                         metavar=("LABEL", "PIPELINE", "SCENARIO"), help=(
                             "a compared entry: its label, a pipeline "
                             f"({', '.join(PIPELINES)}) and a scenario YAML ('default': "
                             "the built-in one); repeat for each entry"))
    compare.add_argument("--reuse", type=Path, nargs="+", default=[], metavar="FOLDER", help=(
        "earlier catch-rate runs whose records of the same throws, pipeline and scenario "
        "are taken instead of simulating them again"))
    compare.add_argument("--verify", type=whole_number(1), default=3, help=(
        "re-simulate this many reused throws per entry first; an entry whose stored "
        "records differ from today's code is simulated afresh (default 3)"))
    latency = kinds.add_parser("latency", help=(
        "compute time per stage and for the whole chain, per pipeline"))
    _add_common(latency, 2)
    report = commands.add_parser("report", help=(
        "rebuild an experiment's report from its records (no simulation)"))
    report.add_argument("folder", type=Path, help="the experiment folder")


def _scenario(args) -> Scenario:
    return load_scenario(args.scenario) if args.scenario else Scenario()


def _check_ray(address: str | None) -> None:
    if address is not None:
        from drake_catch.experiments.engine import connect_ray
        connect_ray(address)


def _validate_cells(scenario_yaml: str, pipelines: list[str], param, values) -> None:
    """Builds one diagram per pipeline, so weights or scenario errors stop the run now."""
    from drake_catch.cell import build_cell
    base = load_scenario(yaml_text=scenario_yaml)
    if param is not None:
        base = set_parameter(base, param, values[0])
    for pipeline in pipelines:
        build_cell(apply_pipeline(load_scenario(yaml_text=dump_scenario(base)), pipeline))


def run_experiment(args) -> int:
    if args.experiment_kind == "compare":
        from drake_catch.experiments.compare import run_compare
        return run_compare(args)
    scenario = _scenario(args)
    scenario_yaml = dump_scenario(scenario)
    kind = args.experiment_kind
    pipelines = ["oracle"] if kind == "tof" else list(dict.fromkeys(args.pipelines))
    param, values = None, None
    if kind == "sweep":
        check_parameter_name(args.param)
        param = args.param
        values = [parse_value(v) for v in args.values]
        for value in values:
            set_parameter(scenario, param, value)
    _check_ray(args.ray)
    check_writable_folder(args.out, "--out")
    from drake_catch.experiments.records import scenario_sha256
    manifest = new_manifest(
        kind, scenario_yaml, scenario_sha256(scenario), param=param, pipelines=pipelines,
        throws=args.throws, first_seed=args.first_seed, values=values)
    claim_for_this_command(args.out, manifest, args.first_seed)
    _validate_cells(scenario_yaml, pipelines, param, values)
    if kind == "latency":
        return _run_latency(args, manifest)

    from drake_catch.experiments.engine import run_jobs
    from drake_catch.experiments.journal import Journal, JournalError
    from drake_catch.experiments.playbacks import write_playbacks
    from drake_catch.experiments.report import build_report, load_results, print_summary

    jobs = plan_jobs(manifest)
    try:
        records = run_jobs(jobs, Journal(args.out / RECORDS), workers=args.workers,
                           ray_address=args.ray, description=kind)
    except JournalError as error:
        raise UsageError(str(error)) from None
    if args.playbacks:
        _, records, _ = load_results(args.out)
        write_playbacks(args.out, scenario_yaml, records, pipelines, args.playbacks)
    summary = build_report(args.out)
    print_summary(kind, summary)
    errors = sum(r.get("status") == "error" for r in records)
    print(f"report: {args.out / 'report.md'}")
    if errors:
        print(f"drake-catch: {errors} throws could not be simulated; their error records "
              f"are in {args.out / RECORDS}", file=sys.stderr)
        return EXIT_THROW_ERRORS
    return 0


def _run_latency(args, manifest: dict) -> int:
    from drake_catch.experiments.latency import time_pipeline
    from drake_catch.experiments.report import PAPER_LATENCY_MS

    jobs = plan_jobs(manifest)
    results = {}
    for pipeline in manifest["settings"]["pipelines"]:
        print(f"timing {pipeline} ...", file=sys.stderr, flush=True)
        results[pipeline] = time_pipeline([j for j in jobs if j.pipeline == pipeline])
    low, high = PAPER_LATENCY_MS
    lines = ["# Compute time per stage (the paper: 128-176 ms, sensor input to a new "
             "interception point)", "",
             f"- drake-catch {manifest['version']}, {args.throws} throws per pipeline and "
             "distance, one process, timed with a monotonic clock on this machine",
             "- chain: the predictor per estimate plus the newest camera and radar "
             "localisation it used", "",
             "| pipeline | stage | calls | median [ms] | 95th percentile [ms] |",
             "|---|---|---|---|---|"]
    for pipeline, stages in results.items():
        for stage, row in sorted(stages.items(), key=lambda kv: (kv[0] == "chain", kv[0])):
            lines.append(f"| {pipeline} | {stage} | {row['calls']} | {1000 * row['p50_s']:.2f} "
                         f"| {1000 * row['p95_s']:.2f} |")
            if stage == "chain":
                print(f"{pipeline:17s} chain median {1000 * row['p50_s']:.1f} ms, 95th "
                      f"percentile {1000 * row['p95_s']:.1f} ms (paper {low}-{high} ms)")
    lines += ["", f"The paper's whole chain: {low}-{high} ms.", "", "```yaml",
              manifest["scenario_yaml"].rstrip(), "```", ""]
    summary = {"kind": "latency", "version": manifest["version"],
               "settings": manifest["settings"], "paper_ms": [low, high], "stages": results}
    write_text_atomically(args.out / "summary.json", json.dumps(summary, indent=1) + "\n")
    write_text_atomically(args.out / "report.md", "\n".join(lines))
    print(f"report: {args.out / 'report.md'}")
    return 0


def run_report(args) -> int:
    from drake_catch.experiments.report import ReportError, build_report, print_summary
    try:
        summary = build_report(args.folder)
    except ReportError as error:
        raise UsageError(str(error)) from None
    print_summary(summary["kind"], summary)
    print(f"report: {args.folder / 'report.md'}")
    return 0
