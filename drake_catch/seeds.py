"""Seed blocks: tuning and tests below 10000, published experiments from 100000 up.

A number is a claim about throws nobody tuned on, so every published experiment draws
its throws from the held-out block, and tests, benchmarks and tuning keep to the tuning
block. Seed s throws from the scenario's distance s mod (number of distances), as
`drake-catch simulate --seed s` does, so any throw of an experiment can be re-run alone.
"""

from __future__ import annotations

TUNING_BLOCK = range(0, 10_000)
HELD_OUT_START = 100_000
# The first 10,000 held-out seeds, which every published experiment draws from: no
# dataset's throw may be one of them (see is_evaluation_seed).
HELD_OUT_RESERVED = range(HELD_OUT_START, HELD_OUT_START + 10_000)


def block_name(seed: int) -> str:
    """Which block a seed belongs to: 'tuning', 'held-out' or 'unassigned'."""
    if seed in TUNING_BLOCK:
        return "tuning"
    return "held-out" if seed >= HELD_OUT_START else "unassigned"


def is_evaluation_seed(seed: int) -> bool:
    """Whether tests, tuning or a published experiment may throw seed `seed`.

    No training dataset may throw one (drake_catch.learning.shards.sample_seed keeps out).
    """
    return seed in TUNING_BLOCK or seed in HELD_OUT_RESERVED


def distance_for_seed(seed: int, distances_m: list[float]) -> float:
    """The scenario's distance that seed `seed` throws from (the CLI's rule)."""
    return float(distances_m[seed % len(distances_m)])


def seeds_per_distance(first_seed: int, throws_per_distance: int,
                       distances_m: list[float]) -> list[tuple[float, int]]:
    """(distance, seed) pairs: `throws_per_distance` consecutive-by-rule seeds each."""
    count = throws_per_distance * len(distances_m)
    return [(distance_for_seed(seed, distances_m), seed)
            for seed in range(first_seed, first_seed + count)]
