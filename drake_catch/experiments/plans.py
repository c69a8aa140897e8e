"""The throws each experiment kind runs, from its manifest's settings.

The same settings always give the same job list, so a report can be rebuilt, and a run
resumed, from the manifest alone.
"""

from __future__ import annotations

from drake_catch.experiments.jobs import ThrowJob
from drake_catch.scenario import scenario_from_text
from drake_catch.seeds import seeds_per_distance

KINDS = ("catch-rate", "tof", "sweep", "latency", "compare")


def plan_jobs(manifest: dict) -> list[ThrowJob]:
    """Every throw of the experiment, pipeline by pipeline (and value by value)."""
    settings = manifest["settings"]
    if manifest.get("kind") == "compare":  # entry by entry, each in its own scenario
        distances = scenario_from_text(manifest["scenario_yaml"]).throw.distances_m
        pairs = seeds_per_distance(settings["first_seed"], settings["throws"], distances)
        return [ThrowJob(entry["scenario_yaml"], entry["pipeline"], distance, seed,
                         label=entry["label"])
                for entry in settings["entries"] for distance, seed in pairs]
    scenario_yaml = manifest["scenario_yaml"]
    distances = scenario_from_text(scenario_yaml).throw.distances_m
    param = manifest.get("param")
    if param == "distance_m":  # the swept value is the distance: N seeds per value
        distances = [distances[0]]
    pairs = seeds_per_distance(settings["first_seed"], settings["throws"], distances)
    values = settings.get("values") or [None]
    jobs = []
    for value in values:
        for pipeline in settings["pipelines"]:
            for distance, seed in pairs:
                if param == "distance_m":
                    distance = float(value)
                jobs.append(ThrowJob(scenario_yaml, pipeline, distance, seed, param, value))
    return jobs
