"""`experiment compare`: named (pipeline, scenario) entries on the same throws, one report.

Pipelines that need different scenarios (the identified flight model, another predictor's
weights) can only be compared throw by throw if they run on the same seeds; an entry
names its label, pipeline and scenario. Earlier runs' records are reused where they were
simulated for exactly the entry's scenario and pipeline (today's schema and defaults
over the run's stored scenario), and only after today's code reproduces a sample of them
(caught or not, and what precedes the first contact, within the spread another CPU
gives): an entry whose sample differs is simulated afresh.
"""

from __future__ import annotations

import hashlib
import json
import sys
from dataclasses import dataclass
from pathlib import Path

import yaml

from drake_catch.arguments import UsageError, check_writable_folder
from drake_catch.cell import build_cell
from drake_catch.experiments.engine import connect_ray, run_jobs
from drake_catch.experiments.jobs import ThrowJob
from drake_catch.experiments.journal import Journal, JournalError
from drake_catch.experiments.manifest import RECORDS, claim_for_this_command, new_manifest
from drake_catch.experiments.pipelines import (
    apply_pipeline,
    check_pipeline,
    without_unread_weights,
)
from drake_catch.experiments.plans import plan_jobs
from drake_catch.experiments.records import scenario_sha256, weights_sha256
from drake_catch.experiments.report import ReportError, build_report, load_results
from drake_catch.experiments.verification import VERIFICATION, same_throw
from drake_catch.scenario import (
    Scenario,
    ScenarioError,
    dump_scenario,
    load_scenario,
    scenario_from_text,
)

DEFAULT_SCENARIO = "default"
# Scenario sections that decide the throw itself: entries must agree on them.
_THROW_SECTIONS = ("seed", "throw", "aerodynamics")


@dataclass(frozen=True)
class CompareRequest:
    """`experiment compare`: entries on the same throws, with what may be reused."""

    out: Path
    entry: tuple[tuple[str, str, str], ...]  # (label, pipeline, scenario file or 'default')
    throws: int
    first_seed: int
    workers: int | None = None
    ray: str | None = None
    reuse: tuple[Path, ...] = ()
    verify: int = 3
    progress: bool = True  # a progress bar on stderr


@dataclass(frozen=True)
class Entry:
    """One compared pipeline: its label, the pipeline name and the scenario it runs in."""

    label: str
    pipeline: str
    scenario_file: str
    scenario_yaml: str

    def scenario(self) -> Scenario:
        """The scenario a throw of this entry runs: the file's, with the pipeline applied."""
        return apply_pipeline(scenario_from_text(self.scenario_yaml), self.pipeline)


def parse_entry(values: list[str]) -> Entry:
    """An entry from --entry LABEL PIPELINE SCENARIO; UsageError naming what is wrong."""
    label, pipeline, scenario_file = values
    if not label.strip() or "|" in label:
        raise UsageError(f"--entry {label!r}: a label must be non-empty and without '|'")
    try:
        check_pipeline(pipeline)
        scenario = (Scenario() if scenario_file == DEFAULT_SCENARIO
                    else load_scenario(scenario_file))
    except ScenarioError as error:
        raise UsageError(f"--entry {label}: {error}") from None
    return Entry(label, pipeline, scenario_file, dump_scenario(scenario))


def _check_same_throws(entries: list[Entry], sections=_THROW_SECTIONS) -> None:
    """Entries must throw the same toys the same way, or their records do not pair up."""
    first = scenario_from_text(entries[0].scenario_yaml)
    for entry in entries[1:]:
        other = scenario_from_text(entry.scenario_yaml)
        for section in sections:
            if getattr(first, section) != getattr(other, section):  # dataclasses compare
                raise UsageError(
                    f"--entry {entry.label}: its scenario's {section} differs from that of "
                    f"--entry {entries[0].label}; compared entries must make the same throws")


def compare_manifest(entries: list[Entry], throws: int, first_seed: int, verify: int,
                     reuse: list[Path], **extra) -> dict:
    """The manifest of a comparison; `extra` settings (a budget's sources) go with it."""
    described = []
    for entry in entries:
        scenario = entry.scenario()
        described.append({"label": entry.label, "pipeline": entry.pipeline,
                          "scenario_file": entry.scenario_file,
                          "scenario_sha256": scenario_sha256(scenario),
                          "weights_sha256": weights_sha256(scenario),
                          "scenario_yaml": entry.scenario_yaml})
    identity = [{k: e[k] for k in ("label", "pipeline", "scenario_sha256", "weights_sha256")}
                for e in described]
    combined = hashlib.sha256(json.dumps(identity, sort_keys=True).encode()).hexdigest()
    return new_manifest("compare", entries[0].scenario_yaml, combined, entries=described,
                        pipelines=[e.label for e in entries], throws=throws,
                        first_seed=first_seed, values=None, verify=verify,
                        reuse=[str(folder) for folder in reuse], **extra)


def reuse_sha256(scenario: Scenario) -> str:
    """The hash that reuse compares: the scenario's, less weights its pipeline never loads."""
    return scenario_sha256(without_unread_weights(scenario))


def reusable_records(folder: Path, pipeline: str, entry_hash: str) -> tuple[dict, str]:
    """An earlier run's records of `pipeline` by (distance, seed), and why (or why not).

    `entry_hash` is the entry's reuse_sha256. Records are returned only if the run
    simulated the entry's scenario (up to weights files the pipeline never loads), with
    the same networks' weights where its records name them (those before 0.11.0 do not:
    the re-simulated sample checks those).
    """
    return _reusable(_load_run(folder), pipeline, entry_hash)


def _load_run(folder: Path) -> tuple[dict, list[dict]]:
    """An earlier run's manifest and records; UsageError if it is not one."""
    try:
        manifest, records, _ = load_results(folder)
    except ReportError as error:
        raise UsageError(f"--reuse {error}") from None
    return manifest, records


def _reusable(run: tuple[dict, list[dict]], pipeline: str, entry_hash: str
              ) -> tuple[dict, str]:
    manifest, records = run
    if manifest["kind"] == "compare":
        return _reusable_from_compare(manifest, records, pipeline, entry_hash)
    if manifest["kind"] not in ("catch-rate", "tof") or manifest.get("param") is not None:
        return {}, (f"a {manifest['kind']} experiment (only catch-rate, tof and compare are "
                    "reused)")
    if pipeline not in manifest["settings"]["pipelines"]:
        return {}, f"no {pipeline} throws"
    return _matching_records(manifest["scenario_yaml"], manifest["version"], records,
                             pipeline, entry_hash, lambda r: r["pipeline"] == pipeline)


def _reusable_from_compare(manifest: dict, records: list[dict], pipeline: str,
                           entry_hash: str) -> tuple[dict, str]:
    """An earlier comparison's records of the first of its entries that matches."""
    reasons = []
    for stored in manifest["settings"]["entries"]:
        if stored["pipeline"] != pipeline:
            continue
        found, reason = _matching_records(
            stored["scenario_yaml"], manifest["version"], records, pipeline, entry_hash,
            lambda r, label=stored["label"]: r.get("entry") == label)
        if found:
            return found, f"entry {stored['label']}: {reason}"
        reasons.append(f"entry {stored['label']}: {reason}")
    return {}, "; ".join(reasons) or f"no {pipeline} entry"


def _matching_records(scenario_yaml: str, version: str, records: list[dict], pipeline: str,
                      entry_hash: str, belongs) -> tuple[dict, str]:
    """The records `belongs` picks, if they were simulated for the entry's scenario."""
    try:
        scenario = apply_pipeline(scenario_from_text(scenario_yaml), pipeline)
    except ScenarioError as error:
        return {}, f"its scenario no longer loads ({error})"
    if reuse_sha256(scenario) != entry_hash:
        return {}, "another scenario"
    weights = weights_sha256(scenario)
    found = {(round(r["distance_m"], 3), r["seed"]): r for r in records
             if belongs(r) and r.get("status") == "ok"
             and r.get("weights_sha256", weights) == weights}
    if not found:
        return {}, "other networks' weights"
    missing = _key_paths(yaml.safe_load(dump_scenario(scenario))) - _key_paths(
        yaml.safe_load(scenario_yaml) or {})
    names = ", ".join(sorted(m.rstrip(".") for m in missing)[:3])
    later = (f"; its stored scenario predates {len(missing)} keys ({names}"
             f"{', ...' if len(missing) > 3 else ''}), which take today's defaults (the "
             "re-simulated sample checks them)") if missing else ""
    return found, f"{len(found)} records (drake-catch {version}){later}"


def _key_paths(tree, prefix: str = "") -> set[str]:
    """The dotted paths of a YAML mapping's leaves."""
    if not isinstance(tree, dict):
        return {prefix}
    return set().union(*(_key_paths(v, f"{prefix}{k}.") for k, v in tree.items())) or {prefix}




def _candidates(jobs: list[ThrowJob], entries: list[Entry],
                reuse: list[Path], done: set[str]) -> dict[str, list[tuple[ThrowJob, dict]]]:
    """Per entry: (job, stored record, source) for the throws an earlier run holds."""
    hashes = {entry.label: reuse_sha256(entry.scenario()) for entry in entries}
    runs = {folder: _load_run(folder) for folder in reuse}  # each read once
    found: dict[str, list] = {entry.label: [] for entry in entries}
    for entry in entries:
        sources = []
        for folder in reuse:
            records, reason = _reusable(runs[folder], entry.pipeline, hashes[entry.label])
            if records:
                print(f"{entry.label}: {folder}: {reason}, simulated for this scenario",
                      file=sys.stderr)
                sources.append((folder, records))
        for job in jobs:
            if job.label != entry.label or job.key in done:
                continue
            for folder, records in sources:
                record = records.get((round(job.distance_m, 3), job.seed))
                if record is not None:
                    found[entry.label].append((job, record, folder))
                    break
    return found


def _verify_and_reuse(request: CompareRequest, jobs, entries, manifest, journal: Journal) -> None:
    """Re-simulates a sample of each entry's reusable records; copies them if reproduced."""
    done = {record["job"] for record in journal.load()}
    candidates = _candidates(jobs, entries, request.reuse, done)
    samples = {label: found[:request.verify] for label, found in candidates.items()}
    sample_jobs = [job for found in samples.values() for job, _, _ in found]
    checked = {}
    if sample_jobs:
        try:
            for record in run_jobs(sample_jobs, Journal(request.out / VERIFICATION),
                                   workers=request.workers, ray_address=request.ray,
                                   description="verify reused", progress=request.progress):
                checked[record["job"]] = record
        except JournalError as error:
            raise UsageError(str(error)) from None
    for label, found in candidates.items():
        if not found:
            continue
        differences = {job.key: same_throw(stored, checked[job.key])
                       for job, stored, _ in samples[label]}
        bad = {key: keys for key, keys in differences.items() if keys}
        if bad:
            key, keys = next(iter(bad.items()))
            print(f"drake-catch: {label}: {len(bad)} of {len(differences)} re-simulated "
                  f"throws differ from the stored records ({key}: {', '.join(keys[:4])}); "
                  "its throws are simulated afresh", file=sys.stderr)
            continue
        for job, stored, folder in found:
            source = (f"{stored['reused_from']} via {folder.name}" if stored.get("reused_from")
                      else f"{folder.name} (drake-catch {stored.get('version', '?')})")
            journal.append({**stored, "job": job.key, "entry": label, "reused_from": source})


def run_compare(request: CompareRequest) -> tuple[dict, list[dict]]:
    """Checks the entries, claims the folder, reuses what it may, simulates the rest.

    Returns the report's summary and every record; UsageError for bad input.
    """
    entries = [parse_entry(values) for values in request.entry]
    return run_entries(request, entries)


def run_entries(request: CompareRequest, entries: list[Entry], same_sections=_THROW_SECTIONS,
                **extra) -> tuple[dict, list[dict]]:
    """Runs checked entries as one comparison (request.entry is not read); see run_compare.

    `same_sections`: the scenario sections every entry must share; `extra`: settings the
    manifest keeps for the report (an error budget's sources).
    """
    labels = [entry.label for entry in entries]
    duplicated = sorted({label for label in labels if labels.count(label) > 1})
    if duplicated:
        raise UsageError(f"--entry {duplicated[0]}: the label is given twice")
    _check_same_throws(entries, same_sections)
    for folder in request.reuse:
        if not (folder / RECORDS).is_file():
            raise UsageError(f"--reuse {folder}: no {RECORDS}; not an experiment folder")
    check_writable_folder(request.out, "--out")
    if request.ray is not None:
        connect_ray(request.ray)
    manifest = compare_manifest(entries, request.throws, request.first_seed, request.verify,
                                request.reuse, **extra)
    claim_for_this_command(request.out, manifest, request.first_seed)
    for entry in entries:  # weights or scenario errors stop the run before any throw
        build_cell(entry.scenario())

    jobs = plan_jobs(manifest)
    journal = Journal(request.out / RECORDS)
    try:
        if request.reuse:
            _verify_and_reuse(request, jobs, entries, manifest, journal)
        records = run_jobs(jobs, journal, workers=request.workers, ray_address=request.ray,
                           description="compare", progress=request.progress)
    except JournalError as error:
        raise UsageError(str(error)) from None
    return build_report(request.out), records
