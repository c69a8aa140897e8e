"""Compute time of each pipeline stage, timed on the throws of a closed-loop run.

Each stage's own call is timed with a monotonic clock while the throw is simulated:
the camera localiser per rendered frame, the radar filter per radar frame (a repeated
call on the same frame is not counted), the predictor per estimate. The chain is what
the paper's 128-176 ms covers, sensor input to a new interception point: per estimate,
the predictor plus the newest camera and radar localisation it was computed from.
Rendering and the camera model are the simulator's cost, reported apart. Timings depend
on the machine; nothing here enters a record.
"""

from __future__ import annotations

import time
from collections import defaultdict

import numpy as np

from drake_catch.cell import build_cell
from drake_catch.contracts import CameraFrame
from drake_catch.experiments.jobs import ThrowJob


class StageTimer:
    """Wraps a system's method so that each call's duration is recorded by stage."""

    def __init__(self):
        self.samples: dict[str, list[float]] = defaultdict(list)
        self.last: dict[str, float] = {}

    def wrap(self, owner, attribute: str, stage: str, chain: tuple[str, ...] = (),
             counts=None, once_per_input: bool = False) -> None:
        """Times `owner.attribute`.

        `counts(first_argument)` picks the calls that count; with `once_per_input` a
        repeated call on the same input object does not count.
        """
        inner = getattr(owner, attribute)
        previous = [None]

        def timed(*args, **kwargs):
            start = time.perf_counter()
            result = inner(*args, **kwargs)
            duration = time.perf_counter() - start
            argument = args[0] if args else None
            repeated = once_per_input and argument is not None and argument is previous[0]
            previous[0] = argument
            if not repeated and (counts is None or counts(argument)):
                self.samples[stage].append(duration)
                self.last[stage] = duration
                if chain:
                    self.samples["chain"].append(
                        duration + sum(self.last.get(s, 0.0) for s in chain))
            return result
        setattr(owner, attribute, timed)


def instrument(cell) -> StageTimer:
    """Times every stage the cell has; returns the timer that collects the samples."""
    timer = StageTimer()
    diagram = cell.diagram
    names = {system.get_name(): system for system in diagram.GetSystems()}
    if cell.camera_model is not None:
        timer.wrap(cell.camera_model, "process", "camera model (simulation)")
        timer.wrap(cell.camera_model, "_render_and_process", "render + camera model (simulation)")
    localisers = [n for n in ("colour_filter", "cnn_localizer") if n in names]
    for name in localisers:  # per rendered frame (not the frames Piglet could not be in)
        timer.wrap(names[name], "locate", f"camera localiser ({name})",
                   counts=lambda frame: isinstance(frame, CameraFrame), once_per_input=True)
    if "radar_filter" in names:
        timer.wrap(names["radar_filter"], "locate", "radar filter", once_per_input=True)
    upstream = tuple(f"camera localiser ({n})" for n in localisers)
    upstream += ("radar filter",) if "radar_filter" in names else ()
    predictor = cell.predictor
    if hasattr(predictor, "predict"):
        timer.wrap(predictor, "predict", f"predictor ({predictor.predictor_name})", upstream)
    else:
        timer.wrap(predictor, "true_crossing", "predictor (oracle)", upstream)
    return timer


def time_pipeline(job_list: list[ThrowJob]) -> dict[str, dict]:
    """Median and 95th percentile per stage [s] over the jobs (one pipeline), in-process."""
    cell = build_cell(job_list[0].scenario())
    warm_up = job_list[0]
    cell.simulate(cell.sample_throw(warm_up.distance_m, warm_up.seed))  # caches, first render
    timer = instrument(cell)
    for job in job_list:
        cell.simulate(cell.sample_throw(job.distance_m, job.seed))
    return {stage: {"calls": len(values), "p50_s": float(np.median(values)),
                    "p95_s": float(np.percentile(values, 95))}
            for stage, values in timer.samples.items()}
