"""`drake-catch evaluate-localizers`: camera localisers side by side on freshly rendered frames.

Each frame is a seeded throw seen at a random time of its drag flight (the localisation
dataset's sampler, at the camera's full resolution, through the scenario's camera
model), by default in the plain cell the closed loop renders. Every localiser sees the
same frames through the same believed camera pose, and each answer is compared with
Piglet's true centre in the paper frame: as answered; with surface points (colour
filter, cnn_mask) moved to the centre by the EKF's surface offset along the line of
sight, the way the EKF uses them; and the localiser's own error, the same but through
the camera's true pose instead of the believed one (the calibration error is the
camera's, not the localiser's). A sweep over the colour exposure scales the motion
blur (Piglet's image-plane velocity times the exposure), the paper's argument for its
CNN; frames whose blur is at least `strong_blur_px` are reported on their own.
"""

from __future__ import annotations

import copy
import json
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from tqdm import tqdm

from drake_catch.assets import MODELS_DIR
from drake_catch.contracts import CameraFrame, Detection
from drake_catch.learning.localization_data import LocalizationDataConfig, LocalizationSampler
from drake_catch.registry import LOCALIZERS
from drake_catch.scenario import Scenario
from drake_catch.world.mounting import surface_to_centre

STRONG_BLUR_PX = 8.0


@dataclass
class ComparisonConfig:
    localizers: list[str] = field(default_factory=lambda: list(LOCALIZERS.names()))
    samples: int = 200
    seed: int = 31
    # Lab conditions besides the plain cell (0: the loop's own scene only).
    environments: int = 0
    exposures_s: list[float] | None = None  # None: the scenario's exposure only
    strong_blur_px: float = STRONG_BLUR_PX


def make_localizer(name: str, scenario: Scenario, sampler: LocalizationSampler):
    return LOCALIZERS[name].build(scenario.perception, scenario.camera,
                                  sampler.X_PC_believed)


def blur_px(sampler: LocalizationSampler, p_P: np.ndarray, v_P: np.ndarray,
            exposure_s: float) -> np.ndarray:
    """Piglet's image-plane motion during the colour exposure (u, v) [px]."""
    X_CP = sampler.X_PC_true.inverse()
    p = X_CP @ np.asarray(p_P, float)
    v = X_CP.rotation() @ np.asarray(v_P, float)
    f = sampler.scenario.camera.focal_px
    return f * exposure_s * np.array([(v[0] * p[2] - p[0] * v[2]) / p[2] ** 2,
                                      (v[1] * p[2] - p[1] * v[2]) / p[2] ** 2])


def answer_errors(answer: Detection, sampler: LocalizationSampler, offset_m: float,
                  truth_P: np.ndarray) -> tuple[float, float, float]:
    """(as answered, at the centre, own: at the centre through the true pose) [m]."""
    p = np.asarray(answer.position_m)
    surface = answer.sensor_position_m is not None

    def centre(point, sensor):
        return surface_to_centre(point, sensor, offset_m) if surface else point

    p_true = sampler.X_PC_true @ (sampler.X_PC_believed.inverse() @ p)
    return (float(np.linalg.norm(p - truth_P)),
            float(np.linalg.norm(centre(p, answer.sensor_position_m) - truth_P)),
            float(np.linalg.norm(centre(p_true, sampler.X_PC_true.translation()) - truth_P)))


def _stats(errors: np.ndarray) -> dict:
    if len(errors) == 0:
        return {"median_m": None, "p95_m": None}
    return {"median_m": float(np.median(errors)), "p95_m": float(np.percentile(errors, 95))}


def compare_at_exposure(scenario: Scenario, config: ComparisonConfig, exposure_s: float,
                        show_progress: bool = False) -> dict:
    """Every localiser on the same `config.samples` frames at one colour exposure."""
    scenario = copy.deepcopy(scenario)
    scenario.camera.exposure_s = exposure_s
    data = LocalizationDataConfig(seed=config.seed, environments=config.environments,
                                  plain_cell_fraction=1.0 if config.environments == 0 else 0.25)
    sampler = LocalizationSampler(scenario, data)
    localizers = {name: make_localizer(name, scenario, sampler) for name in config.localizers}
    offset = scenario.predictor.ekf.camera_surface_offset_m
    rows = []
    for index in tqdm(range(config.samples), disable=not show_progress,
                      desc=f"exposure {exposure_s * 1000:.0f} ms", unit="frame"):
        drawn = sampler.draw(index)
        frame = drawn.frame
        present = frame.visible_px >= data.min_visible_px
        row = {"present": present, "blur_px": float(np.linalg.norm(
            blur_px(sampler, frame.p_P, drawn.velocity_P, exposure_s)))}
        camera_frame = CameraFrame(drawn.time_s, 0, frame.colour, frame.depth_m)
        for name, localizer in localizers.items():
            answer = localizer.locate(camera_frame)
            row[name] = (answer_errors(answer, sampler, offset, frame.p_P)
                         if isinstance(answer, Detection) else None)
        rows.append(row)
    return summarise(rows, config, exposure_s)


def summarise(rows: list[dict], config: ComparisonConfig, exposure_s: float) -> dict:
    present = np.array([r["present"] for r in rows], bool)
    blur = np.array([r["blur_px"] for r in rows])
    strong = present & (blur >= config.strong_blur_px)
    all_detect = present.copy()
    for name in config.localizers:
        all_detect &= np.array([r[name] is not None for r in rows])
    result = {"exposure_s": exposure_s, "frames": len(rows),
              "frames_with_piglet": int(present.sum()),
              "median_blur_px": float(np.median(blur[present])) if present.any() else None,
              "frames_with_strong_blur": int(strong.sum()),
              "frames_all_detect": int(all_detect.sum()), "localizers": {}}
    for name in config.localizers:
        found = np.array([r[name] is not None for r in rows])
        raw = np.array([r[name][0] if r[name] else np.nan for r in rows])
        centre = np.array([r[name][1] if r[name] else np.nan for r in rows])
        own = np.array([r[name][2] if r[name] else np.nan for r in rows])
        result["localizers"][name] = {
            "detection_rate": float(found[present].mean()) if present.any() else None,
            "false_detection_rate": float(found[~present].mean()) if (~present).any() else None,
            "error": _stats(raw[present & found]),
            "centre_error": _stats(centre[present & found]),
            "centre_error_all_detect": _stats(centre[all_detect]),
            "own_error": _stats(own[present & found]),
            "own_error_all_detect": _stats(own[all_detect]),
            "strong_blur_detection_rate": float(found[strong].mean()) if strong.any() else None,
            "strong_blur_centre_error": _stats(centre[strong & found]),
            "strong_blur_own_error": _stats(own[strong & found]),
        }
    return result


def _weights(scenario: Scenario, config: ComparisonConfig) -> dict[str, str]:
    """The weights file of each compared network, as a path within the checkout if it is."""
    from drake_catch.networks.weights import weights_path  # torch: only here
    chosen = {"cnn": (scenario.perception.cnn_weights, "localizer"),
              "cnn_mask": (scenario.perception.cnn_mask_weights, "segmenter")}
    out = {}
    for name, (text, network) in chosen.items():
        if name in config.localizers:
            path = weights_path(text, network).resolve()
            inside = path.is_relative_to(MODELS_DIR.parent)
            out[name] = str(path.relative_to(MODELS_DIR.parent) if inside else path)
    return out


def compare_localizers(scenario: Scenario, config: ComparisonConfig,
                       show_progress: bool = False) -> dict:
    exposures = config.exposures_s or [scenario.camera.exposure_s]
    return {"config": {**config.__dict__, "exposures_s": exposures,
                       "object": scenario.throw.object, "weights": _weights(scenario, config)},
            "results": [compare_at_exposure(scenario, config, e, show_progress)
                        for e in exposures]}


def _cm(value: float | None) -> str:
    return "-" if value is None else f"{100 * value:.1f}"


def _pct(value: float | None) -> str:
    return "-" if value is None else f"{100 * value:.0f} %"


def markdown_table(report: dict) -> str:
    """One row per exposure and localiser."""
    lines = ["| exposure | median blur | localiser | detected | false | error p50 / p95 | "
             "centre error p50 / p95 | own error p50 / p95 | all detect: own p50 | "
             "strong blur: detected, own p50 |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for result in report["results"]:
        for name, r in result["localizers"].items():
            lines.append(
                f"| {1000 * result['exposure_s']:.0f} ms | {result['median_blur_px'] or 0:.1f} px "
                f"| {name} | {_pct(r['detection_rate'])} | {_pct(r['false_detection_rate'])} "
                f"| {_cm(r['error']['median_m'])} / {_cm(r['error']['p95_m'])} cm "
                f"| {_cm(r['centre_error']['median_m'])} / {_cm(r['centre_error']['p95_m'])} cm "
                f"| {_cm(r['own_error']['median_m'])} / {_cm(r['own_error']['p95_m'])} cm "
                f"| {_cm(r['own_error_all_detect']['median_m'])} cm "
                f"| {_pct(r['strong_blur_detection_rate'])} "
                f"({result['frames_with_strong_blur']}), "
                f"{_cm(r['strong_blur_own_error']['median_m'])} cm |")
    return "\n".join(lines) + "\n"


def write_report(report: dict, out: Path) -> None:
    """`out` (JSON) and `out` with .md (the table), each written atomically."""
    for path, text in ((out, json.dumps(report, indent=1) + "\n"),
                       (out.with_suffix(".md"), markdown_table(report))):
        temporary = path.with_name(f".{path.name}.partial")
        temporary.write_text(text)
        os.replace(temporary, path)
