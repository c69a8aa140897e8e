"""Each predictor on recorded free flights, sampled the way our sensors sample.

A flight is sampled at `rate_hz` from a random phase, each sample moved by Gaussian
noise of `noise_m` per axis (seeded), and becomes a camera Detection with that
covariance. For each lead time L, the prediction that would reach the arm L before
the recorded crossing comes from the detections captured up to L + `latency_s` before
it, through the same estimator functions the closed loop's predictors call
(DragEkf.intercept, ballistic_intercept, CnnEstimator). Its error is the distance on
the plane between the predicted and the recorded crossing.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from drake_catch.contracts import Detection, Sensor, Track
from drake_catch.recorded.flights import Flight
from drake_catch.registry import PREDICTORS, resolve_factory


def offline_predictor_names() -> tuple[str, ...]:
    """The registered predictors that run without the diagram, ours (the EKF) first."""
    names = [n for n in PREDICTORS.names() if PREDICTORS[n].offline_estimator is not None]
    return tuple(sorted(names, key=lambda name: name != "ekf"))


# A zero-noise sampling still needs a covariance for the EKF [m].
_MIN_STD_M = 0.001


@dataclass(frozen=True)
class Sampling:
    """How flights are turned into detections."""

    rate_hz: float = 30.0
    noise_m: float = 0.01
    latency_s: float = 0.0
    lead_times_s: tuple[float, ...] = (0.1, 0.2, 0.3, 0.5)
    seed: int = 0


@dataclass
class FlightResult:
    """One flight's crossing and each predictor's error per lead time (None: no answer)."""

    source: str
    flight: int
    duration_s: float
    crossing_xy_m: tuple[float, float]
    detections: int
    errors_m: dict[str, dict[str, float | None]] = field(default_factory=dict)


def make_estimators(names: tuple[str, ...], drag_per_m: float,
                    min_points: int = 4) -> dict[str, object]:
    """The closed loop's estimator function for each named predictor (Track in, answer out).

    Each is its registry entry's offline estimator (drake_catch.registry), built with the
    recorded toy's drag.
    """
    estimators = {}
    for name in names:
        entry = PREDICTORS[name] if name in PREDICTORS else None
        if entry is None or entry.offline_estimator is None:
            raise ValueError(f"unknown predictor {name!r}; expected one of "
                             f"{', '.join(offline_predictor_names())}")
        estimators[name] = resolve_factory(entry.offline_estimator)(drag_per_m, min_points)
    return estimators


def sample_flight(flight: Flight, sampling: Sampling, rng: np.random.Generator) -> Track:
    """Detections of the flight before its crossing, at the sensor rate, with noise."""
    period = 1.0 / sampling.rate_hz
    first = flight.time_s[0] + rng.uniform(0.0, period)
    times = np.arange(first, flight.crossing_time_s, period)
    std = max(sampling.noise_m, _MIN_STD_M)
    covariance = tuple((std**2 * np.eye(3)).ravel())
    positions = np.column_stack([np.interp(times, flight.time_s, flight.position_m[:, i])
                                 for i in range(3)])
    if sampling.noise_m > 0:
        positions = positions + rng.normal(0.0, sampling.noise_m, positions.shape)
    return Track(tuple(Detection(float(t), tuple(map(float, p)), Sensor.CAMERA, covariance)
                       for t, p in zip(times, positions)))


def evaluate_flight(flight: Flight, estimators: dict, sampling: Sampling,
                    rng: np.random.Generator) -> FlightResult:
    """Every predictor's crossing error at every lead time, for one flight."""
    track = sample_flight(flight, sampling, rng)
    result = FlightResult(flight.source, flight.number,
                          float(flight.crossing_time_s - flight.time_s[0]),
                          flight.crossing_xy_m, len(track.detections))
    truth = np.asarray(flight.crossing_xy_m)
    for name, estimate in estimators.items():
        result.errors_m[name] = {}
        for lead in sampling.lead_times_s:
            cutoff = flight.crossing_time_s - lead - sampling.latency_s
            prefix = Track(tuple(d for d in track.detections if d.capture_time_s <= cutoff))
            answer = estimate(prefix) if len(prefix.detections) >= 3 else None
            error = (None if answer is None
                     else float(np.linalg.norm(np.asarray(answer[0]) - truth)))
            result.errors_m[name][f"{lead:g}"] = error
    return result


def summarise(results: list[FlightResult], names: tuple[str, ...],
              sampling: Sampling) -> list[dict]:
    """Median and p95 error [m] and how many flights had an answer, per predictor and lead."""
    rows = []
    for name in names:
        for lead in sampling.lead_times_s:
            key = f"{lead:g}"
            errors = [r.errors_m[name][key] for r in results
                      if r.errors_m[name][key] is not None]
            rows.append({
                "predictor": name, "lead_s": lead, "flights": len(results),
                "answered": len(errors),
                "median_m": float(np.median(errors)) if errors else None,
                "p95_m": float(np.percentile(errors, 95)) if errors else None})
    return rows


def markdown_report(summary: list[dict], results: list[FlightResult], sampling: Sampling,
                    drag_per_m: float, sources: list[str]) -> str:
    """The summary as a Markdown table, with how it was made."""
    def cm(value):
        return "-" if value is None else f"{100 * value:.1f}"
    lines = [
        "# Predictors on recorded trajectories",
        "",
        f"- {len(results)} free flights from {len(sources)} file(s)",
        f"- sampled at {sampling.rate_hz:g} Hz with {100 * sampling.noise_m:g} cm noise per "
        f"axis (seed {sampling.seed}), {1000 * sampling.latency_s:g} ms latency",
        f"- EKF drag prior k = {drag_per_m:.4f} 1/m",
        "- error: distance on the plane between the predicted and the recorded crossing, "
        "for the prediction available `lead` before the crossing",
        "",
        "| predictor | lead [s] | answered | error median [cm] | error p95 [cm] |",
        "|---|---|---|---|---|",
    ]
    for row in summary:
        lines.append(f"| {row['predictor']} | {row['lead_s']:g} | {row['answered']}/"
                     f"{row['flights']} | {cm(row['median_m'])} | {cm(row['p95_m'])} |")
    lines += ["", "![median error per lead time](errors.png)", "", "## Flights", "",
              "| file | flight | free flight before the plane [s] | detections "
              "| crossing X, Y [m] |",
              "|---|---|---|---|---|"]
    for r in results:
        lines.append(f"| {r.source} | {r.flight} | {r.duration_s:.3f} | {r.detections} | "
                     f"{r.crossing_xy_m[0]:.3f}, {r.crossing_xy_m[1]:.3f} |")
    return "\n".join(lines) + "\n"


def plot_errors(summary: list[dict], names: tuple[str, ...], path) -> None:
    """Median (solid) and p95 (dashed) error against lead time, one colour per predictor."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figure, axes = plt.subplots(figsize=(6, 4))
    for name in names:
        rows = [r for r in summary if r["predictor"] == name and r["median_m"] is not None]
        if not rows:
            continue
        leads = [r["lead_s"] for r in rows]
        line, = axes.plot(leads, [100 * r["median_m"] for r in rows], "o-", label=name)
        axes.plot(leads, [100 * r["p95_m"] for r in rows], "--", color=line.get_color())
    axes.set_xlabel("lead time before the crossing [s]")
    axes.set_ylabel("crossing error [cm] (median, p95 dashed)")
    axes.grid(True, alpha=0.3)
    axes.legend()
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def result_dict(result: FlightResult) -> dict:
    data = asdict(result)
    data["crossing_xy_m"] = list(result.crossing_xy_m)
    return data
