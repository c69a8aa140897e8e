"""Running an experiment (catch-rate, tof, sweep, latency) from a typed request.

Every input is checked, and the output folder claimed, before anything is simulated;
bad input raises UsageError or ScenarioError naming the value and what is allowed.
"""

from __future__ import annotations

import json
import sys
from dataclasses import dataclass
from pathlib import Path

from drake_catch.arguments import UsageError, check_writable_folder
from drake_catch.cell import build_cell
from drake_catch.experiments.engine import connect_ray, run_jobs
from drake_catch.experiments.journal import Journal, JournalError
from drake_catch.experiments.latency import time_pipeline
from drake_catch.experiments.manifest import RECORDS, claim_for_this_command, new_manifest
from drake_catch.experiments.overrides import check_parameter_name, parse_value, set_parameter
from drake_catch.experiments.pipelines import apply_pipeline
from drake_catch.experiments.plans import plan_jobs
from drake_catch.experiments.playbacks import write_playbacks
from drake_catch.experiments.records import scenario_sha256
from drake_catch.experiments.report import PAPER_LATENCY_MS, build_report, load_results
from drake_catch.files import write_text_atomically
from drake_catch.scenario import Scenario, dump_scenario, load_scenario, scenario_from_text

KINDS = ("catch-rate", "tof", "sweep", "latency")


@dataclass(frozen=True)
class ExperimentRequest:
    """One experiment: what to run, on which throws, where, and how."""

    kind: str  # one of KINDS
    out: Path
    throws: int  # per pipeline and distance
    first_seed: int
    scenario: Path | None = None  # None: the built-in defaults
    pipelines: tuple[str, ...] = ("oracle",)
    param: str | None = None  # a sweep's parameter, and its values as YAML text
    values: tuple[str, ...] = ()
    workers: int | None = None
    ray: str | None = None
    playbacks: int = 0
    progress: bool = True  # a progress bar on stderr


def _validate_cells(scenario_yaml: str, pipelines: list[str], param, values) -> None:
    """Builds one diagram per pipeline, so weights or scenario errors stop the run now."""
    base = scenario_from_text(scenario_yaml)
    if param is not None:
        base = set_parameter(base, param, values[0])
    for pipeline in pipelines:
        build_cell(apply_pipeline(scenario_from_text(dump_scenario(base)), pipeline))


def run_experiment(request: ExperimentRequest) -> tuple[dict, list[dict]]:
    """Checks, claims the folder, runs every throw (resuming), writes the report.

    Returns the report's summary and the records (for latency: its summary and none).
    """
    scenario = load_scenario(request.scenario) if request.scenario else Scenario()
    scenario_yaml = dump_scenario(scenario)
    kind = request.kind
    pipelines = ["oracle"] if kind == "tof" else list(dict.fromkeys(request.pipelines))
    param, values = None, None
    if kind == "sweep":
        check_parameter_name(request.param)
        param = request.param
        values = [parse_value(v) for v in request.values]
        for value in values:
            set_parameter(scenario, param, value)
    if request.ray is not None:
        connect_ray(request.ray)
    check_writable_folder(request.out, "--out")
    manifest = new_manifest(
        kind, scenario_yaml, scenario_sha256(scenario), param=param, pipelines=pipelines,
        throws=request.throws, first_seed=request.first_seed, values=values,
        playbacks=request.playbacks)
    claim_for_this_command(request.out, manifest, request.first_seed)
    _validate_cells(scenario_yaml, pipelines, param, values)
    if kind == "latency":
        return _run_latency(request, manifest), []
    jobs = plan_jobs(manifest)
    try:
        records = run_jobs(jobs, Journal(request.out / RECORDS), workers=request.workers,
                           ray_address=request.ray, description=kind,
                           progress=request.progress)
    except JournalError as error:
        raise UsageError(str(error)) from None
    if request.playbacks:
        _, records, _ = load_results(request.out)
        write_playbacks(request.out, scenario_yaml, records, pipelines, request.playbacks)
    return build_report(request.out), records


def _run_latency(request: ExperimentRequest, manifest: dict) -> dict:
    """Times each stage over the jobs in this process; writes its own report."""
    jobs = plan_jobs(manifest)
    results = {}
    for pipeline in manifest["settings"]["pipelines"]:
        print(f"timing {pipeline} ...", file=sys.stderr, flush=True)
        results[pipeline] = time_pipeline([j for j in jobs if j.pipeline == pipeline])
    low, high = PAPER_LATENCY_MS
    lines = ["# Compute time per stage (the paper: 128-176 ms, sensor input to a new "
             "interception point)", "",
             f"- drake-catch {manifest['version']}, {request.throws} throws per pipeline and "
             "distance, one process, timed with a monotonic clock on this machine",
             "- chain: the predictor per estimate plus the newest camera and radar "
             "localisation it used", "",
             "| pipeline | stage | calls | median [ms] | 95th percentile [ms] |",
             "|---|---|---|---|---|"]
    for pipeline, stages in results.items():
        for stage, row in sorted(stages.items(), key=lambda kv: (kv[0] == "chain", kv[0])):
            lines.append(f"| {pipeline} | {stage} | {row['calls']} | {1000 * row['p50_s']:.2f} "
                         f"| {1000 * row['p95_s']:.2f} |")
    lines += ["", f"The paper's whole chain: {low}-{high} ms.", "", "```yaml",
              manifest["scenario_yaml"].rstrip(), "```", ""]
    summary = {"kind": "latency", "version": manifest["version"],
               "settings": manifest["settings"], "paper_ms": [low, high], "stages": results}
    write_text_atomically(request.out / "summary.json", json.dumps(summary, indent=1) + "\n")
    write_text_atomically(request.out / "report.md", "\n".join(lines))
    return summary
