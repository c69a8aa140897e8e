"""Job functions for the batch engine's tests: fast fake throws, and workers that die.

They run in spawned worker processes, so they live in an importable module.
"""

import os
from pathlib import Path


def fake_record(job) -> dict:
    return {"job": job.key, "status": "ok", "pipeline": job.pipeline, "seed": job.seed,
            "distance_m": job.distance_m, "param": job.param, "value": job.value,
            "caught": job.seed % 2 == 0, "outcome": "caught" if job.seed % 2 == 0 else "floor"}


def fake_throw(job, cells) -> dict:
    """A record that says which process ran it and whether it had to build the "cell"."""
    built = job.cell_key not in cells
    cells.setdefault(job.cell_key, os.getpid())
    return {**fake_record(job), "worker_pid": os.getpid(), "built_cell": built}


def dies_on_seed_3(job, cells) -> dict:
    if job.seed == 3:
        os._exit(9)  # as if the process were killed mid-throw
    return fake_record(job)


def dies_once_on_seed_3(job, cells) -> dict:
    """Dies the first time it meets seed 3 (a marker file remembers), then succeeds."""
    marker = Path(os.environ["ENGINE_FAULTS_DIR"]) / f"seed{job.seed}.died"
    if job.seed == 3 and not marker.exists():
        marker.touch()
        os._exit(9)
    return fake_record(job)


def raises_on_seed_2(job, cells) -> dict:
    if job.seed == 2:
        raise RuntimeError("diverged\nsecond line")
    return fake_record(job)
