"""One throw's record: what `simulate --json` prints per throw, and what experiments store.

Records hold only what the simulation decides (no wall-clock times, no host names), so
the same seed gives the same record in any process on the same CPU, locally or on Ray;
another CPU rounds differently (vectorised kernels), which contact and the sensors'
marginal throws amplify.
"""

from __future__ import annotations

import functools
import hashlib
import math
from pathlib import Path

import numpy as np

from drake_catch import __version__
from drake_catch.scenario import Scenario, dump_scenario, resolve_localizer


def finite_or_none(value):
    """JSON has no inf or NaN: such numbers become null (also inside lists)."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, (list, tuple)):
        return [finite_or_none(v) for v in value]
    return value


def scenario_sha256(scenario: Scenario) -> str:
    """A hash of every scenario value (its YAML dump), naming the scenario in records."""
    return hashlib.sha256(dump_scenario(scenario).encode()).hexdigest()


@functools.lru_cache(maxsize=16)
def _file_sha256(path: str, mtime_ns: int, size: int) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def weights_sha256(scenario: Scenario) -> dict[str, str]:
    """The sha256 of each weights file the scenario's networks load ('' if missing)."""
    files = {}
    localizer = resolve_localizer(scenario)
    if localizer in ("cnn", "cnn_mask") or scenario.predictor.name == "cnn":
        from drake_catch.networks.weights import weights_path  # imports torch
        if localizer == "cnn":
            files["localizer"] = weights_path(scenario.perception.cnn_weights, "localizer")
        elif localizer == "cnn_mask":
            files["segmenter"] = weights_path(scenario.perception.cnn_mask_weights,
                                              "segmenter")
        if scenario.predictor.name == "cnn":
            files["predictor"] = weights_path(scenario.predictor.cnn_weights, "predictor")
    hashes = {}
    for network, path in files.items():
        stat = path.stat() if path.is_file() else None
        hashes[network] = "" if stat is None else _file_sha256(
            str(path.resolve()), stat.st_mtime_ns, stat.st_size)
    return hashes


def throw_record(throw, result, scenario: Scenario) -> dict:
    """The judged throw, its release, and what perception saw, JSON-ready."""
    speed = float(np.linalg.norm(throw.velocity_m_s))
    horizontal = math.hypot(throw.velocity_m_s[0], throw.velocity_m_s[2])
    record = {
        "seed": throw.seed,
        "distance_m": throw.distance_m,
        "predictor": scenario.predictor.name,
        "localizer": resolve_localizer(scenario),
        **result.as_dict(),
        "release_position_m": throw.position_m.tolist(),
        "release_speed_m_s": speed,
        "release_angle_deg": math.degrees(math.atan2(throw.velocity_m_s[1], horizontal)),
        "spin_rad_s": float(np.linalg.norm(throw.angular_velocity_rad_s)),
        "aim_xy_m": throw.aim_xy_m.tolist(),
        "intended_flight_time_s": throw.intended_flight_time_s,
    }
    return {key: finite_or_none(value) for key, value in record.items()}


def experiment_record(job, throw, result, scenario: Scenario) -> dict:
    """A throw record plus what names it in an experiment: job, pipeline, version, hash."""
    return {"job": job.key, "status": "ok", "pipeline": job.pipeline, **_entry(job),
            "param": job.param, "value": job.value, **throw_record(throw, result, scenario),
            "version": __version__, "scenario_sha256": scenario_sha256(scenario),
            "weights_sha256": weights_sha256(scenario)}


def _entry(job) -> dict:
    """The compared entry's label, in the records of `experiment compare` only."""
    label = getattr(job, "label", None)
    return {} if label is None else {"entry": label}


def error_record(job, message: str, scenario_hash: str | None) -> dict:
    """The record of a throw that could not be simulated (the run goes on)."""
    return {"job": job.key, "status": "error", "pipeline": job.pipeline, **_entry(job),
            "param": job.param, "value": job.value, "seed": job.seed,
            "distance_m": job.distance_m, "caught": False, "outcome": "error",
            "error": message, "version": __version__, "scenario_sha256": scenario_hash}
