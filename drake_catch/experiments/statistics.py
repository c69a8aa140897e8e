"""Summaries of throw records: catch rates with Wilson intervals, outcomes, errors.

The Wilson score interval (Wilson 1927) keeps its coverage near 95 % for small counts
and rates near 0 or 1, where the normal approximation fails (Brown, Cai and DasGupta,
Statistical Science 16(2), 2001).
"""

from __future__ import annotations

import math
from collections import Counter

import numpy as np

Z_95 = 1.959963984540054  # the standard normal's 97.5 % quantile
OUTCOMES = ("caught", "reflex", "floor", "left_basket", "timeout", "error")


def wilson_interval(successes: int, trials: int, z: float = Z_95) -> tuple[float, float]:
    """The Wilson score interval for a binomial proportion (0, 1 for no trials)."""
    if trials <= 0:
        return 0.0, 1.0
    if not 0 <= successes <= trials:
        raise ValueError(f"successes {successes} not in 0..{trials}")
    p = successes / trials
    denominator = 1 + z * z / trials
    centre = (p + z * z / (2 * trials)) / denominator
    half = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / denominator
    # All or none: the bound is exactly 1 or 0 (rounding would put it a hair inside).
    low = 0.0 if successes == 0 else max(0.0, centre - half)
    high = 1.0 if successes == trials else min(1.0, centre + half)
    return low, high


def quantiles(values: list[float], qs=(50, 95)) -> dict[str, float | None]:
    """Median and other percentiles of the finite values, or None when there are none."""
    finite = [v for v in values if v is not None and math.isfinite(v)]
    if not finite:
        return {f"p{q}": None for q in qs}
    return {f"p{q}": float(np.percentile(finite, q)) for q in qs}


def summarise(records: list[dict]) -> dict:
    """Catch rate, its interval, outcomes, miss and estimate errors of a group of throws."""
    n = len(records)
    caught = sum(bool(r["caught"]) for r in records)
    low, high = wilson_interval(caught, n)
    outcomes = Counter(r["outcome"] for r in records)
    ok = [r for r in records if r.get("status", "ok") == "ok"]
    with_estimate = [r for r in ok if r.get("final_intercept_xy_m") is not None]
    no_estimate = [r for r in ok if r.get("final_intercept_xy_m") is None]
    goal_late = [r for r in with_estimate if r.get("time_to_goal_s") is not None
                 and r.get("time_of_flight_s") is not None
                 and r["time_to_goal_s"] > r["time_of_flight_s"]]
    goal_never = [r for r in with_estimate if r.get("time_to_goal_s") is None]
    return {
        "throws": n,
        "caught": caught,
        "catch_rate": caught / n if n else None,
        "catch_rate_95": [low, high],
        "outcomes": {name: outcomes.get(name, 0) for name in OUTCOMES},
        "miss_distance_m": quantiles([r.get("miss_distance_m") for r in ok]),
        "final_estimate_error_m": quantiles([r.get("final_intercept_error_m") for r in ok]),
        "share_no_estimate": len(no_estimate) / len(ok) if ok else None,
        "share_goal_after_crossing": len(goal_late) / len(ok) if ok else None,
        "share_goal_never_reached": len(goal_never) / len(ok) if ok else None,
        "time_of_flight_s": {
            "min": _extreme(min, ok), "p50": quantiles(
                [r.get("time_of_flight_s") for r in ok])["p50"], "max": _extreme(max, ok)},
        "seeds_missed": sorted(r["seed"] for r in records if not r["caught"]),
    }


def safety_summary(records: list[dict], upper_torque_nm: list[float],
                   upper_force: list[float]) -> dict | None:
    """What Franka's safety layer saw: violations, and the peaks against the thresholds.

    None for records made before the judge measured it. A ratio is the largest over the
    joints (or wrench components) of the throw's peak over its upper threshold.
    """
    measured = [r for r in records if r.get("status", "ok") == "ok"
                and r.get("peak_external_torque_nm") is not None]
    if not measured:
        return None
    torque = [max(p / u for p, u in zip(r["peak_external_torque_nm"], upper_torque_nm))
              for r in measured]
    force = [max(p / u for p, u in zip(r["peak_external_wrench"], upper_force))
             for r in measured]
    caught = [r for r in measured if r["caught"]]

    def within(r: dict, scale: float) -> bool:
        return (max(r["peak_joint_speed_ratio"]) <= 1.0
                and all(p <= scale * u for p, u in zip(r["peak_external_torque_nm"],
                                                      upper_torque_nm))
                and all(p <= scale * u for p, u in zip(r["peak_external_wrench"], upper_force)))
    kinds = Counter(r["safety_violation_kind"] for r in measured if r["safety_violation_kind"])
    return {
        "throws": len(measured),
        "reflex": sum(r["outcome"] == "reflex" for r in measured),
        "violations": sum(kinds.values()),
        "violations_by_kind": dict(kinds),
        "caught_without_violation": sum(r["safety_violation_kind"] is None for r in caught),
        # Catches whose whole-throw peaks stay within the collision thresholds scaled up
        # (as labs that catch raise them) and within the joint speed limits.
        "caught_within_scaled_thresholds": {
            f"{scale:g}x": sum(within(r, scale) for r in caught) for scale in (2, 3, 5)},
        "peak_torque_ratio": quantiles(torque),
        "peak_force_ratio": quantiles(force),
        "peak_torque_nm": quantiles([max(r["peak_external_torque_nm"]) for r in measured]),
        "peak_force_n": quantiles([max(r["peak_external_wrench"][:3]) for r in measured]),
        "share_catches_within_speed_limit": (
            sum(max(r["peak_joint_speed_ratio"]) <= 1.0 for r in caught) / len(caught)
            if caught else None),
    }


def _extreme(function, records: list[dict]) -> float | None:
    values = [r["time_of_flight_s"] for r in records if r.get("time_of_flight_s") is not None]
    return function(values) if values else None


def group(records: list[dict], *keys: str) -> dict[tuple, list[dict]]:
    """Records grouped by the values of `keys`, in first-seen order."""
    groups: dict[tuple, list[dict]] = {}
    for record in records:
        groups.setdefault(tuple(record.get(k) for k in keys), []).append(record)
    return groups


def sign_test(only_first: int, only_second: int) -> float:
    """The exact two-sided sign test's p on discordant pairs (McNemar's exact test)."""
    from scipy.stats import binomtest
    n = only_first + only_second
    return 1.0 if n == 0 else float(binomtest(only_first, n, 0.5).pvalue)


def paired_comparisons(records: list[dict], names: list[str], by: str = "entry"
                       ) -> dict[tuple[str, str], dict]:
    """Each ordered pair of groups on the throws both ran: who caught what the other missed.

    Throws pair up by distance and seed; p is the exact sign test's on the discordant ones.
    """
    caught = {name: {} for name in names}
    for record in records:
        if record.get(by) in caught:
            caught[record[by]][(round(record["distance_m"], 3), record["seed"])] = bool(
                record["caught"])
    pairs = {}
    for a in names:
        for b in names:
            if a == b:
                continue
            common = caught[a].keys() & caught[b].keys()
            only_a = sum(caught[a][k] and not caught[b][k] for k in common)
            only_b = sum(caught[b][k] and not caught[a][k] for k in common)
            pairs[(a, b)] = {"throws": len(common), "only_first": only_a,
                             "only_second": only_b, "p_value": sign_test(only_a, only_b)}
    return pairs


def paired_difference_interval(both: int, only_first: int, only_second: int, neither: int,
                               z: float = Z_95) -> tuple[float, float]:
    """Newcombe's hybrid score interval (his method 10) for p_first - p_second, paired.

    The two rates are counted on the same throws, so their errors correlate; the Wald
    interval collapses to zero width when no throw is discordant and undercovers near 0
    and 1. Newcombe, "Improved confidence intervals for the difference between binomial
    proportions based on paired data", Statistics in Medicine 17 (1998) 2635-2650.
    """
    counts = (both, only_first, only_second, neither)
    if min(counts) < 0:
        raise ValueError(f"paired counts {counts} must not be negative")
    n = sum(counts)
    if n == 0:
        return -1.0, 1.0
    first, second = both + only_first, both + only_second
    p1, p2 = first / n, second / n
    l1, u1 = wilson_interval(first, n, z)
    l2, u2 = wilson_interval(second, n, z)
    margins = first * (n - first) * second * (n - second)
    agreement = both * neither - only_first * only_second
    if agreement > n / 2:
        corrected = agreement - n / 2
    elif agreement >= 0:
        corrected = 0.0
    else:
        corrected = agreement
    phi = corrected / math.sqrt(margins) if margins > 0 else 0.0
    difference = p1 - p2
    low = difference - math.sqrt(max(0.0, (p1 - l1) ** 2 - 2 * phi * (p1 - l1) * (u2 - p2)
                                     + (u2 - p2) ** 2))
    high = difference + math.sqrt(max(0.0, (u1 - p1) ** 2 - 2 * phi * (u1 - p1) * (p2 - l2)
                                      + (p2 - l2) ** 2))
    return max(-1.0, low), min(1.0, high)
