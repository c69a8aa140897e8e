"""`drake-catch experiment ...` and `drake-catch report DIR`: the paper's section V at scale.

The options become an ExperimentRequest (experiments.runner) or a CompareRequest
(experiments.compare); every input is checked, and the output folder claimed, before
anything is simulated; bad input gets one line and exit code 2.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from drake_catch.arguments import UsageError, check_writable_folder, whole_number
from drake_catch.assets import MODELS_DIR
from drake_catch.commands.parsing import EXIT_THROW_ERRORS
from drake_catch.experiments.budget import BudgetRequest, run_budget
from drake_catch.experiments.compare import CompareRequest, run_compare
from drake_catch.experiments.manifest import RECORDS
from drake_catch.experiments.overrides import NAMED_PARAMETERS
from drake_catch.experiments.pipelines import PIPELINES, check_pipeline
from drake_catch.experiments.playbacks import rewrite_playbacks
from drake_catch.experiments.report import PLAYBACKS, ReportError, build_report, print_summary
from drake_catch.experiments.results_plan import list_plan, run_plan
from drake_catch.experiments.runner import ExperimentRequest
from drake_catch.experiments.runner import run_experiment as run_experiment_request
from drake_catch.scenario import ScenarioError
from drake_catch.seeds import HELD_OUT_START

DEFAULT_PLAN = MODELS_DIR.parent / "examples" / "results" / "plan.yaml"


def _pipeline(text: str) -> str:
    try:
        return check_pipeline(text)
    except ScenarioError as error:
        raise argparse.ArgumentTypeError(str(error)) from None


def _add_common(parser, default_throws: int, pipelines: bool = True,
                default_pipelines=tuple(PIPELINES), one_scenario: bool = True,
                parallel: bool = True) -> None:
    """The options experiments share; `parallel`: the command runs throws in workers."""
    parser.add_argument("--out", type=Path, required=True, help=(
        "experiment folder: records, report, figures, playbacks (a re-run resumes)"))
    if one_scenario:
        parser.add_argument("--scenario", type=Path, help="scenario YAML (defaults built in)")
    parser.add_argument("--throws-per-distance", dest="throws", type=whole_number(1),
                        default=default_throws, metavar="N", help=(
                            f"throws per pipeline (and value or entry) at each distance "
                            f"(default {default_throws})"))
    parser.add_argument("--seed", dest="first_seed", type=whole_number(0), metavar="SEED",
                        default=HELD_OUT_START, help=(
                            f"first throw's seed; throws use SEED, SEED+1, ..., seed s from "
                            f"distance s mod 2 (default {HELD_OUT_START}, the held-out block; "
                            "tests and tuning keep below 10000)"))
    if pipelines:
        parser.add_argument("--pipelines", type=_pipeline, nargs="+",
                            default=list(default_pipelines), help=(
                                f"pipelines to compare (default: {' '.join(default_pipelines)})"))
    if not parallel:  # a timing run: one process, nothing to play back
        return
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
    budget = kinds.add_parser("budget", help=(
        "an error budget: each pipeline with each error source turned off on its own, on "
        "the same throws, and what each source costs in catches"))
    _add_common(budget, 20, default_pipelines=("colour+ballistic", "colour+cnn", "cnn+cnn",
                                               "colour+ekf"), one_scenario=False)
    budget.add_argument("--scenario", type=Path, help="scenario YAML (defaults built in)")
    budget.add_argument("--source", nargs="+", action="append", default=[],
                        metavar="LABEL KEY=VALUE", help=(
                            "an error source: its label and the scenario keys (dotted, or "
                            f"one of {', '.join(NAMED_PARAMETERS)}) that turn it off, e.g. "
                            "--source radar perception.radar=false; repeat for each source"))
    budget.add_argument("--variant", nargs="+", action="append", default=[],
                        metavar="LABEL KEY=VALUE", help=(
                            "a source set another way rather than off (an unsourced "
                            "choice's other end): its label and the keys that set it, e.g. "
                            "--variant 'in step at the top row' "
                            "camera.colour_depth_offset_s=0; repeat for each variant"))
    budget.add_argument("--reuse", type=Path, nargs="+", default=[], metavar="FOLDER", help=(
        "earlier runs whose records of the same throws, pipeline and scenario are taken "
        "instead of simulating them again (a baseline from a comparison)"))
    budget.add_argument("--verify", type=whole_number(1), default=3, help=(
        "re-simulate this many reused throws per entry first (default 3)"))
    latency = kinds.add_parser("latency", help=(
        "compute time per stage and for the whole chain, per pipeline, in one process"))
    _add_common(latency, 2, parallel=False)
    plan = kinds.add_parser("plan", help=(
        "re-make committed studies from the results plan into a new folder and compare "
        "them with the committed results"))
    plan.add_argument("--out", type=Path, help=(
        "folder for the studies' new folders (one per study; a re-run resumes)"))
    plan.add_argument("--plan", type=Path, default=DEFAULT_PLAN, help=(
        "the results plan (default: examples/results/plan.yaml of this checkout)"))
    plan.add_argument("--study", nargs="+", default=[], metavar="NAME", help=(
        "the studies to run (default: every one; --list names them)"))
    plan.add_argument("--list", action="store_true", help="list the plan's studies and stop")
    playbacks = kinds.add_parser("playbacks", help=(
        "re-simulate an experiment's playback pages from its records (HTML is not "
        "committed)"))
    playbacks.add_argument("folder", type=Path, help="the experiment folder")
    playbacks.add_argument("--per-outcome", type=whole_number(1), help=(
        "this many caught and as many missed throws (default: the run's --playbacks)"))
    report = commands.add_parser("report", help=(
        "rebuild an experiment's report from its records (no simulation)"))
    report.add_argument("folder", type=Path, help="the experiment folder")


def _request(args) -> ExperimentRequest:
    """The parsed options as the runner's typed request."""
    return ExperimentRequest(
        kind=args.experiment_kind, out=args.out, throws=args.throws,
        first_seed=args.first_seed, scenario=args.scenario,
        pipelines=tuple(getattr(args, "pipelines", None) or ("oracle",)),
        param=getattr(args, "param", None), values=tuple(getattr(args, "values", ()) or ()),
        workers=getattr(args, "workers", None), ray=getattr(args, "ray", None),
        playbacks=getattr(args, "playbacks", 0), progress=not args.quiet)


def _compare_request(args) -> CompareRequest:
    return CompareRequest(out=args.out, entry=tuple(tuple(e) for e in args.entry),
                          throws=args.throws, first_seed=args.first_seed,
                          workers=args.workers, ray=args.ray, reuse=tuple(args.reuse),
                          verify=args.verify, progress=not args.quiet)


def _budget_request(args) -> BudgetRequest:
    return BudgetRequest(out=args.out, scenario=args.scenario,
                         pipelines=tuple(args.pipelines),
                         sources=tuple(tuple(s) for s in args.source),
                         variants=tuple(tuple(v) for v in args.variant), throws=args.throws,
                         first_seed=args.first_seed, workers=args.workers, ray=args.ray,
                         reuse=tuple(args.reuse), verify=args.verify,
                         progress=not args.quiet)


def run_experiment(args) -> int:
    """`experiment KIND`: runs it, prints its summary; exit 1 if a throw raised."""
    if args.experiment_kind == "plan":
        return _run_plan(args)
    if args.experiment_kind == "playbacks":
        pages = rewrite_playbacks(args.folder, args.per_outcome)
        print(f"{len(pages)} playback pages in {args.folder / PLAYBACKS}")
        return 0
    if args.experiment_kind in ("compare", "budget"):
        run = (run_compare(_compare_request(args)) if args.experiment_kind == "compare"
               else run_budget(_budget_request(args)))
        summary, records = run
        kind, out = "catch-rate", args.out
    else:
        summary, records = run_experiment_request(_request(args))
        kind, out = args.experiment_kind, args.out
    if kind == "latency":
        _print_latency(summary)
    else:
        print_summary(kind, summary)
    print(f"report: {out / 'report.md'}")
    errors = sum(r.get("status") == "error" for r in records)
    if errors:
        print(f"drake-catch: {errors} throws could not be simulated; their error records "
              f"are in {out / RECORDS}", file=sys.stderr)
        return EXIT_THROW_ERRORS
    return 0


def _run_plan(args) -> int:
    """`experiment plan`: lists the studies, or runs the chosen ones into --out."""
    if args.plan is None or not args.plan.is_file():
        raise UsageError(f"--plan {args.plan}: no such file (a checkout has "
                         "examples/results/plan.yaml; an installed wheel has none)")
    if args.list:
        return list_plan(args.plan)
    if args.out is None:
        raise UsageError("experiment plan: --out is needed (or --list)")
    check_writable_folder(args.out, "--out")
    return run_plan(args.plan, args.out, args.study, quiet=args.quiet)


def _print_latency(summary: dict) -> None:
    low, high = summary["paper_ms"]
    for pipeline, stages in summary["stages"].items():
        row = stages.get("chain")
        if row is not None:
            print(f"{pipeline:17s} chain median {1000 * row['p50_s']:.1f} ms, 95th "
                  f"percentile {1000 * row['p95_s']:.1f} ms (paper {low}-{high} ms)")


def run_report(args) -> int:
    """`report DIR`: rebuilds an experiment's report from its records."""
    try:
        summary = build_report(args.folder)
    except ReportError as error:
        raise UsageError(str(error)) from None
    print_summary(summary["kind"], summary)
    print(f"report: {args.folder / 'report.md'}")
    return 0
