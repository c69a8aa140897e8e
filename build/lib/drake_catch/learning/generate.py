"""Runs dataset generation, in this process or in worker processes, with a progress bar."""

from __future__ import annotations

import multiprocessing
from pathlib import Path

from tqdm import tqdm

from drake_catch.learning import localization_data, trajectory_data
from drake_catch.learning.shards import ShardPlan, generate
from drake_catch.scenario import Scenario

_SAMPLER = None  # one per worker process


def _make_sampler(kind: str, scenario: Scenario, config):
    if kind == localization_data.KIND:
        return localization_data.LocalizationSampler(scenario, config)
    return trajectory_data.TrajectorySampler(scenario, config)


def _init_worker(kind: str, scenario: Scenario, config) -> None:
    global _SAMPLER
    _SAMPLER = _make_sampler(kind, scenario, config)


def _worker_shard(plan: ShardPlan):
    return plan, _SAMPLER.make_shard(plan)


def generate_dataset(kind: str, out: Path, scenario: Scenario, config, workers: int = 1,
                     show_progress: bool = True) -> dict:
    """Generates or resumes the dataset in `out`; returns its manifest."""
    module = localization_data if kind == localization_data.KIND else trajectory_data
    manifest_config = module.manifest_config(scenario, config)

    def progress(stream, done, total):
        return tqdm(stream, total=total, initial=done, unit="shard", disable=not show_progress,
                    desc=f"{kind} -> {out}")

    if workers == 1:
        sampler = _make_sampler(kind, scenario, config)
        return generate(out, kind, manifest_config, config.split_sizes(), config.shard_size,
                        sampler.make_shard, progress=progress)

    context = multiprocessing.get_context("spawn")
    with context.Pool(workers, initializer=_init_worker,
                      initargs=(kind, scenario, config)) as pool:
        def map_shards(_, plans):
            return pool.imap_unordered(_worker_shard, plans)
        return generate(out, kind, manifest_config, config.split_sizes(), config.shard_size,
                        None, progress=progress, map_shards=map_shards)
