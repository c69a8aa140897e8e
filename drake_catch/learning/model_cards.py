"""Writes the model cards in models/ (cnn_*.md) from the training reports.

    python -m drake_catch.learning.model_cards [--accuracy FILE] [--comparison FILE]

Reads models/cnn_*.json (written by `drake-catch train`, beside the weights), if given
the JSON printed by benchmarks/cnn_accuracy.py (fresh data), and the reports of
`drake-catch evaluate-localizers` and benchmarks/predictor_cross_evaluation.py in
examples/results/, so that every number in a card is one that a command measured.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from drake_catch.assets import MODELS_DIR as MODELS
from drake_catch.assets import checkout_folder
from drake_catch.learning.localizer_comparison import markdown_table


def _comparison(name: str) -> Path:
    """An `evaluate-localizers` report beside the results."""
    return checkout_folder("examples/results") / "localizer_comparison" / name


def _cross_evaluation(name: str) -> Path:
    """A `benchmarks/predictor_cross_evaluation.py` report beside the results."""
    return checkout_folder("examples/results") / "predictor_cross_evaluation" / name


def cm(value) -> str:
    return "n/a" if value is None else f"{100 * value:.1f} cm"


def pct(value) -> str:
    return "n/a" if value is None else f"{100 * value:.1f} %"


def _training_lines(summary: dict) -> list[str]:
    return [
        f"- Epochs: {summary['epochs_trained']} of the {summary['epochs_asked']} asked"
        f" (stopped by: {summary['stopped_by']}); best validation loss at epoch "
        f"{summary['best_epoch']}: {summary['best_validation_loss']:.4f} (always answering the "
        f"training mean: {summary['validation_loss_of_training_mean']:.4f}).",
        f"- Recipe: MSE, Adam, learning rate {summary['learning_rate']:g}, batch "
        f"{summary['batch_size']}, seed {summary['seed']}; {summary['train_samples']} training "
        f"and {summary['validation_samples']} validation samples.",
        f"- Training compute: {summary['training_compute_s'] / 60:.1f} min on "
        f"{summary['threads']} CPU thread(s) of a 2-core machine (no GPU).",
    ]


def _predictor_command(summary: dict, weights: str, folders: int = 1) -> str:
    """The `train predictor` command that the summary's options spell (defaults left out)."""
    data = " ".join(["DIR"] if folders == 1 else [f"DIR{i + 1}" for i in range(folders)])
    words = ["drake-catch train predictor --data", data, f"--weights models/{weights}",
             f"--threads {summary['threads']}"]
    if summary.get("window", 10) != 10:
        words.append(f"--window {summary['window']}")
    if summary.get("normalise_inputs"):
        words.append("--normalise-inputs")
    if summary["learning_rate"] != 1e-4:
        words.append(f"--learning-rate {summary['learning_rate']:g}")
    if summary["epochs"] != 200:
        words.append(f"--epochs {summary['epochs']}")
    if summary["patience"]:
        words.append(f"--patience {summary['patience']}")
    return "`" + " ".join(words) + "`"


def localizer_card(report: dict, fresh: dict | None) -> str:
    s, t = report["summary"], report["test"]
    lines = [
        "# Model card: CNN localiser (`cnn_localizer.pt`)",
        "",
        "The paper's VGG16-style localiser (Catal et al., section IV.B): four (3x3 convolution,"
        " PReLU, 2x2 max-pool) blocks with 16/32/64/64 channels and two dense layers (128,"
        " PReLU; 4) on RGB-D. Out: Piglet's (x, y, z) in the camera frame, normalised by the"
        " training labels' mean and spread, and a presence logit (ours: a frame without Piglet"
        " gives no detection). `CnnLocalizer` takes the position to the paper frame through the"
        " believed camera pose, as the colour filter does.",
        "",
        "## Data",
        "",
        "`drake-catch dataset localization --out DIR --samples 10000 --seed 13` (the"
        " defaults: ground-truth labels, each frame a seeded throw from 4-7 m seen at a random"
        " time of its drag flight, through the scenario's D435 model (depth noise and"
        " dropouts, colour noise, motion blur) on 640x480 renders stored at 120x160; a"
        " quarter in the plain cell as the closed loop renders it, the rest in 64 random lab"
        " conditions (lamp colour and strength, backdrop panels); about 80 % show Piglet):"
        f" {s['train_samples']} / {s['validation_samples']} / {t['frames']} frames, about 16"
        " minutes on 2 cores.",
        "",
        "Input resolution 120x160, not the paper's 480x640: one training step at 480x640"
        " costs about 0.36 s per sample on this machine's CPU, so 200 epochs over 5437"
        " frames would take about 110 hours. Piglet at 7 m still covers about 4x2 pixels.",
        "",
        "## Training",
        "",
        "`drake-catch train localizer --data DIR --weights models/cnn_localizer.pt --augment"
        f" --learning-rate {s['learning_rate']:g} --threads 2 --time-limit-min"
        f" {s['time_limit_min']:g} --patience {s['patience']}`"
        " (one command, resumable: a re-run continues from its checkpoint)",
        "",
        *_training_lines(s),
        "- Augmentation (`--augment`, ours): each training frame is mirrored left-right with"
        " probability 1/2, its label moved with it (x' = -x + z (W - 1 - 2 cx) / f, exact for"
        " the pinhole), and each colour channel scaled by a random gain of +-15 %.",
        "- Loss: MSE on the normalised position of frames that show Piglet, plus binary"
        " cross-entropy on presence.",
        "- The learning curve: `cnn_localizer.png`; everything measured: `cnn_localizer.json`.",
        "- Earlier weights (drake-catch 0.2.0-0.10.0) came from two stages of 80 + 16 min"
        " (5437 frames in 8 lab conditions, then 2591 in 64), beyond the 60 minutes a shipped"
        " network may take here; their test error was 12.5 cm (15.4 cm in new conditions).",
        "",
        "## Test metrics (its test split: unseen throws, the training's lab conditions)",
        "",
        *_localizer_table(t),
    ]
    if fresh:
        lines += ["", f"## On fresh data ({fresh['frames']} frames of dataset seed"
                  f" {fresh['data']['seed']}, the defaults: new throws, and"
                  f" {fresh['data']['environments']} lab conditions not seen in training;"
                  " `benchmarks/cnn_accuracy.py`, `cnn_accuracy_seed2.json`)", "",
                  *_localizer_table(fresh)]
    lines += [
        "",
        "Errors are 3D distances in the paper frame to Piglet's true centre, both localisers"
        " through the same believed camera pose (calibration error 1.2/-0.8/1.5 cm,"
        " 0.6/-0.8/0.4 deg). The colour filter runs on the full 640x480 frame; the CNN on the"
        " 120x160 one.",
        "",
        "## Limits",
        "",
        "- Trained for the default camera (640x480, f = 610 px) at its default mounting;"
        " another camera is refused at load, another mounting is not checked.",
        "- Lab conditions are synthetic (VTK lights, flat panels); no real images were used.",
    ]
    if fresh:
        lines.append(
            f"- Lab conditions it has not seen cost accuracy: median error"
            f" {cm(t['cnn_median_error_m'])} on its test split, "
            f"{cm(fresh['cnn_median_error_m'])} in new conditions (the colour filter: "
            f"{cm(t['colour_filter_median_error_m'])} and "
            f"{cm(fresh['colour_filter_median_error_m'])}).")
        lines.append(
            "- Most of the error is depth, regressed from a 120x160 image; our `cnn_mask`"
            " localiser (`cnn_mask_localizer.md`) reads depth from the depth image instead.")
    lines.append("")
    return "\n".join(lines)


def _localizer_table(t: dict, thrown: str = "Piglet") -> list[str]:
    return [
        "| metric | CNN | colour filter | training mean |",
        "|---|---|---|---|",
        f"| frames (with {thrown}) | {t['frames']} ({t['frames_with_piglet']}) | same | same |",
        f"| median 3D error | {cm(t['cnn_median_error_m'])} | "
        f"{cm(t['colour_filter_median_error_m'])} | {cm(t['trivial_median_error_m'])} |",
        f"| median 3D error, frames both detect ({t['frames_both_detect']}) | "
        f"{cm(t['cnn_median_error_both_m'])} | {cm(t['colour_filter_median_error_both_m'])} | |",
        f"| 95th percentile error | {cm(t['cnn_p95_error_m'])} | | |",
        f"| detection rate ({thrown} in view) | {pct(t['cnn_detection_rate'])} | "
        f"{pct(t['colour_filter_detection_rate'])} | |",
        f"| false detections ({thrown} not in view) | {pct(t['cnn_false_detection_rate'])} | | |",
        f"| presence accuracy | {pct(t['presence_accuracy'])} | | |",
    ]


def _predictor_table(t: dict) -> list[str]:
    rows = [
        "| metric | CNN | ballistic fit | training mean |",
        "|---|---|---|---|",
        f"| tracks / prefixes | {t['tracks']} / {t['prefixes']} | same | same |",
        f"| median intercept error, all prefixes | {cm(t['cnn_median_error_m'])} | "
        f"{cm(t['ballistic_median_error_m'])} (answers {pct(t['ballistic_answered_fraction'])})"
        f" | {cm(t['trivial_median_error_m'])} |",
        f"| same, prefixes where the fit answers | "
        f"{cm(t['cnn_median_error_where_ballistic_answers_m'])} | "
        f"{cm(t['ballistic_median_error_m'])} | |",
        f"| 300 ms before the crossing | {cm(t['cnn_median_error_300ms_before_m'])} | "
        f"{cm(t['ballistic_median_error_300ms_before_m'])} | |",
        f"| last prefix before the crossing | {cm(t['cnn_median_error_last_prefix_m'])} | "
        f"{cm(t['ballistic_median_error_last_prefix_m'])} | |",
    ]
    if "ekf_median_error_m" in t:
        rows.append(f"| our EKF, all prefixes | | | {cm(t['ekf_median_error_m'])} (EKF; answers "
                    f"{pct(t['ekf_answered_fraction'])}) |")
    return rows


def predictor_card(report: dict, fresh: dict | None) -> str:
    s, t = report["summary"], report["test"]
    lines = [
        "# Model card: CNN interception predictor (`cnn_predictor.pt`)",
        "",
        "The paper's predictor (Catal et al., section IV.B): one 1D convolution (32 filters,"
        " width 3, PReLU) over the last ten track points, then three dense layers (64, PReLU;"
        " 32, PReLU; 2). In: ten points, each (X, Y, Z, time since the window's first point,"
        " sensor flag: camera 1, radar 0), zero-padded at the front; out: the crossing (X, Y)"
        " of the plane Z = -0.4 m, normalised by the training targets' mean and spread. The"
        " arrival time our controller contract carries comes from a straight-line fit of Z(t)"
        " over the same ten points.",
        "",
        "## Data",
        "",
        "- `drake-catch dataset trajectories --out DIR --seed 1`: 379 / 40 / 40 throws (the"
        " paper's split) from 4.5-7 m, each simulated in the full cell with both sensors, the"
        " colour filter, the radar filter and the track, the arm catching with the oracle; the"
        " target is the true crossing of the drag flight.",
        f"- Training tracks augmented five times with random X/Y shifts of whole tracks (std"
        f" 15 cm): {s['augmented_train_tracks']} tracks; samples are every prefix"
        " with at least 4 points that ends before the crossing.",
        "",
        "## Training",
        "",
        _predictor_command(s, "cnn_predictor.pt"),
        "",
        *_training_lines(s),
        "- The learning curve: `cnn_predictor.png`; everything measured: `cnn_predictor.json`.",
        "",
        "## Test metrics (the dataset's 40 test throws)",
        "",
        *_predictor_table(t),
    ]
    if fresh:
        lines += ["", "## On fresh throws (dataset seed 2; `benchmarks/cnn_accuracy.py`)", "",
                  *_predictor_table(fresh)]
    lines += [
        "",
        "The ballistic fit is the paper's least-squares fit over the whole prefix (no drag)."
        " Errors are distances on the interception plane to the true crossing.",
        "",
        "## Limits",
        "",
        "- Trained on tracks of the default sensors, filters and mounting; another set-up"
        " changes the noise and the outliers it learned.",
        "- Throws from 4.5-7 m aimed near the basket's home (aim spread 10 cm X, 8 cm Y).",
        "",
    ]
    return "\n".join(lines)


def _comparison_section(comparison: dict) -> list[str]:
    c = comparison["config"]
    scene = ("the plain cell, as the closed loop renders it" if c["environments"] == 0
             else f"{c['environments']} random lab conditions not seen in training")
    weights = "; ".join(f"{name}: `{path}`" for name, path in c.get("weights", {}).items())
    return [
        f"On fresh frames (`drake-catch evaluate-localizers`, seed {c['seed']}, {c['samples']}"
        f" frames per exposure, {scene}" + (f"; weights {weights}" if weights else "") + "):",
        "",
        *markdown_table(comparison).splitlines(),
    ]


# Segmenters trained for another thrown object: weights -> (object's name in a sentence,
# the scenario its dataset was made with, how long its dataset took here, what shared the
# cores while it trained).
OBJECT_SEGMENTERS = {
    "cnn_mask_localizer_tennis_ball.pt": (
        "the tennis ball", "examples/scenarios/tennis_ball.yaml",
        "13 minutes with 1 worker, sharing the cores with an experiment",
        "it shared the 2 cores with an experiment, then with the test suite, for all of its"
        " 40 minutes, so the time limit stopped it at about half the epochs it would have"
        " had alone"),
    "cnn_mask_localizer_foam_ball.pt": (
        "the foam ball", "examples/scenarios/foam_ball.yaml",
        "12.5 minutes with 1 worker, sharing the cores with a trajectory dataset's two",
        "for its first 55 minutes it ran at the lowest priority beside a trajectory"
        " dataset's two workers, two predictor trainings and a 200-throw experiment; run"
        " first with `--time-limit-min 60`, which stopped it at epoch 64 (best 60), then"
        " resumed from its checkpoint with 78 to its 80 epochs, alone"),
}


def segmenter_card(report: dict, comparisons: list[dict],
                   weights: str = "cnn_mask_localizer.pt") -> str:
    s, t = report["summary"], report["test"]
    thrown, scenario, minutes, shared = OBJECT_SEGMENTERS.get(weights, ("Piglet", "", "", ""))
    stem = weights.removesuffix(".pt")
    scenario_flag = f" --scenario {scenario}" if scenario else ""
    on_frames = f"localizer_comparison_{s.get('object', 'piglet')}.json"
    use = (f" Select it with `perception.cnn_mask_weights: models/{weights}` in a scenario"
           f" that throws {thrown} (`{scenario}`)." if scenario else "")
    lines = [
        f"# Model card: CNN mask localiser (`{weights}`, ours)",
        "",
        "Beside the paper's CNN, not instead of it (`perception.localizer: cnn_mask`). The"
        " paper's network regresses (x, y, z) from a 120x160 image and most of its error is"
        f" depth; this one is asked only where {thrown} is." + use
        + " `SegmenterNet`: a small U-Net (three encoder levels of 8/16/32 channels, 3x3"
        " convolutions, PReLU, 2x2 max-pool; a"
        " bottleneck at 1/8 resolution; a 16/8/8-channel decoder with skip connections; 28 k"
        " parameters) on the same 120x160 RGB-D input, out one logit per pixel. `CnnMaskLocalizer`"
        " keeps the connected region above the threshold (0.5) with the most probability,"
        " upsamples its probabilities to 640x480, back-projects those pixels with the"
        " full-resolution depth image, drops depths more than 0.15 m plus three D435 RMS errors"
        " behind the blob's front (the upsampled edge overlaps the background), and answers"
        " the median visible-surface point with the colour filter's covariance model.",
        "",
        "## Data",
        "",
        f"`drake-catch dataset localization --out DIR --samples 4000 --seed 11{scenario_flag}`"
        + " (" + (f"{minutes}; " if minutes else "") + "the defaults:"
        f" a quarter of the frames in the plain cell as the closed loop renders it, the rest"
        f" in 64 random lab conditions; {100 * t['frames_with_piglet'] / t['frames']:.0f} % of"
        f" the test frames show {thrown}): {s['train_samples']} /"
        f" {s['validation_samples']} / {t['frames']} frames. Targets: the share of each"
        f" 120x160 pixel that {thrown} covers in the ideal label image at capture time (the"
        " centre of the motion-blur smear).",
        "",
        "## Training",
        "",
        f"`drake-catch train segmenter --data DIR --weights models/{weights} --threads 2"
        f" --learning-rate 1e-3 --epochs 80 --patience 12 --time-limit-min"
        f" {s.get('time_limit_min') or 40:g}`",
        "",
        *_training_lines(s)[:1],
        f"- Recipe: per-pixel binary cross-entropy plus a soft Dice term, Adam, learning rate"
        f" {s['learning_rate']:g}, batch {s['batch_size']}, seed {s['seed']}; random 64x64"
        f" crops (70 % around {thrown}), flipped left-right, a random gain of +-15 % per colour"
        " channel; validated on whole frames.",
        *_training_lines(s)[2:],
        *([f"- Shared cores: {shared}."] if shared else []),
        f"- The learning curve: `{stem}.png`; everything measured:"
        f" `{stem}.json`.",
        "- Inference: about 6 ms per frame on one core (120x160 input).",
        "",
        "## Test metrics (the dataset's test split, network resolution)",
        "",
        "| metric | value |",
        "|---|---|",
        f"| frames (with {thrown}) | {t['frames']} ({t['frames_with_piglet']}) |",
        f"| presence accuracy | {pct(t['presence_accuracy'])} |",
        f"| detection rate ({thrown} in view) | {pct(t['detection_rate'])} |",
        f"| false detections ({thrown} not in view) | {pct(t['false_detection_rate'])} |",
        f"| mean IoU with the true mask | {t['mean_iou_with_piglet']:.2f} |",
        f"| centroid error, median / p95 (120x160 px) | {t['median_centroid_error_px']:.2f} /"
        f" {t['p95_centroid_error_px']:.2f} |",
    ]
    if comparisons:
        lines += ["", "## Next to the colour filter and the paper's CNN"
                  f" (`{'localizer_comparison*.json' if not scenario else on_frames}`)"]
        for comparison in comparisons:
            lines += ["", *_comparison_section(comparison)]
        blur = comparisons[0]["config"]["strong_blur_px"]
        lines += [
            "",
            f"Errors are 3D distances in the paper frame to {thrown}'s true centre, on the full"
            f" 640x480 frame. \"error\": as answered, through the believed camera pose (the"
            " default calibration error, 1.2/-0.8/1.5 cm and 0.6/-0.8/0.4 deg, which alone"
            " puts a point 5-7 cm off at 5 m); \"at the centre\": surface points moved along"
            " the line of sight by the EKF's surface offset (4 cm for Piglet), as the EKF does;"
            " \"own\": the same through the true"
            " pose, the localiser's own error. Strong blur: at least"
            f" {blur:g} px of {thrown}'s motion during the colour exposure.",
        ]
    piglet_networks = _comparison(on_frames.replace(".json", "_piglet_networks.json"))
    if scenario and piglet_networks.is_file():
        lines += ["", "The networks trained on Piglet, on the same frames"
                  f" (`{piglet_networks.name}`):", "",
                  *markdown_table(json.loads(piglet_networks.read_text())).splitlines()]
    lines += [
        "",
        "## Limits",
        "",
        *([f"- Trained on {thrown} only: for Piglet the shipped `cnn_mask_localizer.pt`."]
          if scenario else []),
        "- Trained for the default camera (640x480, f = 610 px); another camera is refused at"
        " load, another mounting is not checked.",
        "- Lab conditions are synthetic (VTK lights, flat panels); no real images were used.",
        "- Its depth is the D435's: where the depth image has none (motion smear, edges, out"
        " of range) it has none either, like the colour filter.",
        "",
    ]
    return "\n".join(lines)


# The paper's localiser retrained for another thrown object: weights -> (the object's name
# in a sentence, the scenario of its frames and of its use, what shared the cores, where
# its frames came from).
OBJECT_LOCALIZERS = {
    "cnn_localizer_bottle.pt": (
        "the bottle", "examples/scenarios/bottle_padded.yaml",
        "examples/scenarios/bottle_padded_cnn_localizer.yaml",
        "alone on the 2 cores, with a time limit of 20 minutes to leave time for the rest"
        " of this stop; patience 10 stopped it first, at epoch 33 (best 23), after 19.6",
        "Frames made for it with the command of the balls' segmenters' frames (9.7 minutes"
        " with 2 workers, sharing the cores with a closed-loop comparison for the first 6.5;"
        " the bottle has no segmenter of its own: the Piglet-trained one finds it)"),
    "cnn_localizer_tennis_ball.pt": (
        "the tennis ball", "examples/scenarios/tennis_ball.yaml",
        "examples/scenarios/tennis_ball_padded_cnn_localizer.yaml",
        "its first 25 minutes (16 epochs, best validation loss 0.0296) shared the 2 cores"
        " with a closed-loop comparison's worker at a lower priority (nice 10 against its 5)."
        " It was still improving, so it was resumed from its checkpoint alone: the same"
        " command with `--time-limit-min 37`, stopped by hand after 15 minutes at epoch 44,"
        " then with `--time-limit-min 0.2` for one more epoch, which wrote the weights of"
        " its best epoch and this card's numbers",
        "The frames of the tennis ball's segmenter (`cnn_mask_localizer_tennis_ball.md`),"
        " made again with the same command (18 minutes with 1 worker at a low"
        " priority, sharing the cores with a training and a comparison)"),
    "cnn_localizer_foam_ball.pt": (
        "the foam ball", "examples/scenarios/foam_ball.yaml",
        "examples/scenarios/foam_ball_cnn_localizer.yaml",
        "for all of its 25 minutes it shared the 2 cores: with a predictor's training for its"
        " first 6, a localisation dataset's worker and, from its tenth minute, a closed-loop"
        " comparison's worker, both at a lower priority (nice 10 against its 5)",
        "The frames of the foam ball's segmenter (`cnn_mask_localizer_foam_ball.md`), the"
        " same folder"),
}


# The time limit of a training's first run, where it was resumed with others.
FIRST_TIME_LIMIT_MIN = {"cnn_localizer_tennis_ball.pt": 25}


def object_localizer_card(report: dict, weights: str) -> str:
    """The card of the paper's localiser fine-tuned on another object's frames."""
    s, t = report["summary"], report["test"]
    thrown, data_scenario, use_scenario, shared, frames = OBJECT_LOCALIZERS[weights]
    stem = weights.removesuffix(".pt")
    obj = s.get("object", "piglet")
    piglet_networks = _comparison(f"localizer_comparison_{obj}_piglet_networks.json")
    piglet_comparison = json.loads(piglet_networks.read_text())
    piglet_cnn = piglet_comparison["results"][0]["localizers"]["cnn"]
    if piglet_cnn["detection_rate"] >= 0.5:
        piglet_finds = (f" The Piglet-trained weights find {thrown} in"
                        f" {pct(piglet_cnn['detection_rate'])} of fresh frames, but"
                        f" {cm(piglet_cnn['own_error']['median_m'])} off (below).")
    else:
        piglet_finds = f" The Piglet-trained weights do not find {thrown} (below)."
    lines = [
        f"# Model card: the paper's CNN localiser retrained on {thrown} (`{weights}`)",
        "",
        "The paper's localiser, its network unchanged (`cnn_localizer.md`: four (3x3"
        " convolution, PReLU, 2x2 max-pool) blocks and two dense layers on 120x160 RGB-D; out"
        f" (x, y, z) in the camera frame and a presence logit), trained on frames of {thrown}."
        + piglet_finds + " Select it with"
        f" `perception.cnn_weights: models/{weights}` (`{use_scenario}`).",
        "",
        "## Data",
        "",
        f"{frames}: `drake-catch dataset localization --out DIR --samples 4000 --seed 11 --scenario"
        f" {data_scenario}` (ground-truth labels; a quarter of the frames in the plain cell as"
        " the closed loop renders it, the rest in 64 random lab conditions):"
        f" {s['train_samples']} / {s['validation_samples']} / {t['frames']} frames.",
        "",
        "## Training",
        "",
        f"`drake-catch train localizer --data DIR --weights models/{weights} --augment"
        f" --learning-rate {s['learning_rate']:g} --threads {s['threads']} --time-limit-min"
        f" {FIRST_TIME_LIMIT_MIN.get(weights, s['time_limit_min']):g} --patience"
        f" {s['patience']} --init-from models/cnn_localizer.pt`",
        "",
        "- Fine-tuned (ours): it starts from the Piglet-trained weights, not from random ones,"
        " and otherwise follows their recipe (the same augmentation, learning rate, batch and"
        " patience), with a shorter time limit (theirs: 55 minutes).",
        *_training_lines(s),
        f"- Runs: {shared}.",
        f"- The learning curve: `{stem}.png`; everything measured: `{stem}.json`.",
        "",
        "## Test metrics (its test split: unseen throws, the training's lab conditions)",
        "",
        *_localizer_table(t, thrown),
    ]
    comparison = _comparison(f"localizer_comparison_{obj}.json")
    if comparison.is_file():
        lines += ["", "## Next to the colour filter and the segmenter"
                  f" (`{comparison.name}`)", "", *_comparison_section(
                      json.loads(comparison.read_text()))]
    lines += ["", "The networks trained on Piglet, on the same frames"
              f" (`{piglet_networks.name}`):", "", *markdown_table(piglet_comparison).splitlines()]
    lines += [
        "",
        "Errors are 3D distances in the paper frame to the object's true centre, through the"
        " believed camera pose (calibration error 1.2/-0.8/1.5 cm, 0.6/-0.8/0.4 deg) unless"
        " \"own\"; the CNN runs on the 120x160 frame, the others on the full 640x480 one.",
        "",
        "## Limits",
        "",
        f"- Trained on {thrown} only: for Piglet the shipped `cnn_localizer.pt`.",
        "- Trained for the default camera (640x480, f = 610 px) at its default mounting;"
        " another camera is refused at load, another mounting is not checked.",
        "- Lab conditions are synthetic (VTK lights, flat panels); no real images were used.",
        "- Most of its error is depth, regressed from a 120x160 image, as for the Piglet-trained"
        " one.",
        "",
    ]
    return "\n".join(lines)


# The paper's localiser retrained in a paper's lab: weights -> (scenario, what the lab is).
PAPER_LAB_LOCALIZERS = {
    "cnn_localizer_paper_lab.pt": (
        "examples/scenarios/paper_lab.yaml",
        "the D435's colour rows out of step with its depth, in step at the middle row"),
    "cnn_localizer_paper_lab_bottom_row.pt": (
        "examples/scenarios/paper_lab_bottom_row.yaml",
        "the D435's colour rows out of step with its depth, in step at the bottom row"),
}


def paper_lab_localizer_card(report: dict, weights: str) -> str:
    """The card of the paper's localiser retrained in a paper's lab on colour labels."""
    s, t = report["summary"], report["test"]
    stem = weights.removesuffix(".pt")
    scenario, lab = PAPER_LAB_LOCALIZERS[weights]
    lines = [
        f"# Model card: the paper's CNN localiser in the paper's lab (`{weights}`)",
        "",
        "The paper's localiser, its network unchanged (`cnn_localizer.md`), trained by the"
        f" paper's recipe in the paper's lab (`{scenario}`: {lab}, `docs/paper-lab.md`): each"
        " frame labelled with the colour filter's answer, as the paper labelled its frames"
        " with its baseline's, and only where the colour filter succeeded. That lab selects"
        f" it (`perception.cnn_weights: models/{weights}`).",
        "",
        "## Data",
        "",
        "`drake-catch dataset localization --labels colour --out DIR --seed 33 --workers 1"
        f" --scenario {scenario}` (the paper's split; a quarter of the"
        " frames in the plain cell as the closed loop renders it, the rest in 64 random lab"
        f" conditions): {s['train_samples']} / {s['validation_samples']} / {t['frames']} frames.",
        "",
        "## Training",
        "",
        f"`drake-catch train localizer --data DIR --weights models/{weights}"
        f" --init-from models/cnn_localizer.pt --augment --learning-rate"
        f" {s['learning_rate']:g} --threads {s['threads']} --time-limit-min"
        f" {s['time_limit_min']:g} --patience {s['patience']} --label-check-m"
        f" {s['label_check_m']:g}`",
        "",
        "- Fine-tuned (ours): it starts from the default lab's weights, not from random ones,"
        " at the paper's learning rate, with a time limit (the paper: 200 epochs).",
        f"- Checked labels: a frame is kept where the colour filter found Piglet within"
        f" {100 * s['label_check_m']:.0f} cm of its true centre, or nothing where Piglet is out"
        " of view, as a labeller checking the filter's answer would keep it;"
        f" {s['dropped_by_label_check']['train']} training and"
        f" {s['dropped_by_label_check']['validation']} validation frames were dropped (the"
        " filter missed, found the background's depth, or saw Piglet where it was not). The"
        " kept labels keep the filter's small errors (its surface offset, the believed pose);"
        " the test metrics below are against the truth, on every test frame.",
        *_training_lines(s),
        f"- The learning curve: `{stem}.png`; everything measured: `{stem}.json`.",
        "",
        "## Test metrics (its test split: unseen throws in the paper's lab, against the truth)",
        "",
        *_localizer_table(t),
        f"| 95th percentile error, the colour filter | | {cm(t['colour_filter_p95_error_m'])} | |",
        f"| detections over 20 cm off | {pct(t['cnn_over_20cm'])} |"
        f" {pct(t['colour_filter_over_20cm'])} | |",
        "",
        "## Limits",
        "",
        f"- Trained for the camera of `{scenario}`; in the default lab use `cnn_localizer.pt`.",
        "- Lab conditions are synthetic (VTK lights, flat panels); no real images were used.",
        "",
    ]
    return "\n".join(lines)


def long_predictor_card(report: dict) -> str:
    s, t = report["summary"], report["test"]
    lines = [
        "# Model card: CNN predictor with a long window (`cnn_predictor_long.pt`, ours)",
        "",
        "The paper's predictor design (one 1D convolution, 32 filters of width 3, PReLU;"
        " dense 64, 32, 2) with two changes, beside the paper's `cnn_predictor.pt`: it sees"
        f" the last {s['window']} track points (the paper: 10, about 0.17 s of camera and radar"
        " points; 30 are about half a second), and each input feature is standardised by the"
        " training points' mean and spread (the paper's network sees raw metres and seconds,"
        " where Z spans 7 m and time a fraction of a second). Trained on the tracks that our"
        " cnn_mask localiser produces in the loop, so that it learns that localiser's errors."
        " Select it with `predictor.cnn_weights: models/cnn_predictor_long.pt` and"
        " `predictor.cnn_window: 30` (`examples/scenarios/cnn_mask_long_predictor.yaml`).",
        "",
        "## Data",
        "",
        "`drake-catch dataset trajectories --out DIR --localizer cnn_mask --seed 21 --workers"
        " 2`: 379 / 40 / 40 throws (the paper's split) from 4.5-7 m, each simulated in the full"
        " cell with the cnn_mask localiser, the radar filter and the track, the arm on the"
        " oracle (39 minutes with 2 workers, sharing the 2 cores with other jobs). Augmented"
        f" five times with X/Y shifts: {s['augmented_train_tracks']} tracks.",
        "",
        "## Training",
        "",
        _predictor_command(s, "cnn_predictor_long.pt") + "."
        " Chosen over the same with learning rate 1e-3 (validation loss 0.1590, best at"
        " epoch 20) by its validation loss.",
        "",
        *_training_lines(s),
        "- The learning curve: `cnn_predictor_long.png`; everything measured:"
        " `cnn_predictor_long.json`.",
        "",
        "## Test metrics (the dataset's 40 test throws, cnn_mask tracks)",
        "",
        *_predictor_table(t),
        "",
        "On the same 40 test throws the paper's `cnn_predictor.pt` (trained on colour-filter"
        " tracks) is 7.1 cm off at the median over all prefixes, 4.7 cm 300 ms before the"
        " crossing and 7.1 cm at the last prefix.",
        "",
        "## Limits",
        "",
        "- Trained on tracks of the default sensors, the cnn_mask localiser and the default"
        " mounting; 379 throws, no colour-filter tracks in the mix.",
        "- Throws from 4.5-7 m aimed near the basket's home.",
        "",
    ]
    return "\n".join(lines)


# Predictors trained on other localisers' tracks (issue 10): weights -> (title, why).
TRACKS_PREDICTORS = {
    "cnn_predictor_cnn_tracks.pt": (
        "the paper's predictor trained on the paper's CNN localiser's tracks",
        "The paper's predictor, its design and recipe unchanged (`cnn_predictor.md`), trained"
        " on the tracks that the paper's CNN localiser (`cnn_localizer.pt`) produces in the"
        " loop instead of the colour filter's, so that it learns that localiser's errors, as"
        " the paper's hypothesis says it can. Select it with `predictor.cnn_weights:"
        " models/cnn_predictor_cnn_tracks.pt` (`examples/scenarios/cnn_tracks_predictor.yaml`)."),
    "cnn_predictor_long_cnn_tracks.pt": (
        "our long-window predictor trained on the paper's CNN localiser's tracks",
        "Our long-window predictor's design and recipe (`cnn_predictor_long.md`: the paper's"
        " network with a 30-point window and standardised inputs), trained on the tracks"
        " that the paper's CNN localiser (`cnn_localizer.pt`) produces in the loop: the"
        " predictor of ours behind the paper's localiser. Select it with"
        " `predictor.cnn_weights: models/cnn_predictor_long_cnn_tracks.pt` and"
        " `predictor.cnn_window: 30` (`examples/scenarios/cnn_tracks_long_predictor.yaml`)."),
    "cnn_predictor_mix.pt": (
        "the paper's predictor trained on the colour filter's and the CNN localiser's tracks",
        "The paper's predictor, its design and recipe unchanged (`cnn_predictor.md`), trained"
        " on the tracks of both of the paper's localisers together: the colour filter's (the"
        " shipped predictor's own dataset) and the paper's CNN localiser's, so that one"
        " network serves behind either. Select it with `predictor.cnn_weights:"
        " models/cnn_predictor_mix.pt`."),
    "cnn_predictor_paper_lab.pt": (
        "the paper's predictor retrained in the paper's lab",
        "The paper's predictor, its design and recipe unchanged (`cnn_predictor.md`), trained"
        " on the colour filter's tracks in the paper's lab (`examples/scenarios/paper_lab.yaml`:"
        " the rolling-shutter colour stream out of step with depth, the longer depth"
        " exposure), as the paper trained its predictor on the tracks its own cell produced."
        " The paper lab selects it with `predictor.cnn_weights:"
        " models/cnn_predictor_paper_lab.pt`."),
    "cnn_predictor_paper_lab_bottom_row.pt": (
        "the paper's predictor retrained in the paper's lab, in step at the bottom row",
        "The paper's predictor, its design and recipe unchanged (`cnn_predictor.md`), trained"
        " on the colour filter's tracks in the paper's lab with the D435's colour and depth in"
        " step at the bottom row of the frame"
        " (`examples/scenarios/paper_lab_bottom_row.yaml`, the other end of the range whose"
        " middle `paper_lab.yaml` takes), as the paper trained its predictor on the tracks its"
        " own cell produced. That lab selects it with `predictor.cnn_weights:"
        " models/cnn_predictor_paper_lab_bottom_row.pt`."),
    "cnn_predictor_long_mix.pt": (
        "our long-window predictor trained on the colour filter's and the CNN localiser's"
        " tracks",
        "Our long-window predictor's design and recipe (`cnn_predictor_long.md`: the paper's"
        " network with a 30-point window and standardised inputs), trained on the tracks of"
        " both of the paper's localisers together: the colour filter's and the paper's CNN"
        " localiser's (`cnn_localizer.pt`), so that one network serves behind either. Select"
        " it with `predictor.cnn_weights: models/cnn_predictor_long_mix.pt` and"
        " `predictor.cnn_window: 30` (`examples/scenarios/mix_long_predictor.yaml`)."),
    "cnn_predictor_tennis_ball.pt": (
        "the paper's predictor retrained on tennis-ball tracks",
        "The paper's predictor, its design and recipe unchanged (`cnn_predictor.md`), trained"
        " on tracks of thrown tennis balls that our cnn_mask localiser with the tennis-ball"
        " segmenter (`cnn_mask_localizer_tennis_ball.pt`) produces in the loop: the Piglet-trained"
        " predictor does not carry over to the ball's lower drag (k = 0.020 against Piglet's"
        " 0.060 1/m; colour + CNN caught 27 of 100 held-out tennis balls in the padded cup,"
        " `examples/results/tennis_ball_cnn`). With the segmenter it makes the paper's"
        " two-network pipeline for the tennis ball. Select it with `predictor.cnn_weights:"
        " models/cnn_predictor_tennis_ball.pt`"
        " (`examples/scenarios/tennis_ball_padded_cnn.yaml`)."),
    "cnn_predictor_long_tennis_ball.pt": (
        "our long-window predictor retrained on tennis-ball tracks",
        "Our long-window predictor's design and recipe (`cnn_predictor_long.md`: the paper's"
        " network with a 30-point window and standardised inputs), trained on tracks of thrown"
        " tennis balls that our cnn_mask localiser with the tennis-ball segmenter"
        " (`cnn_mask_localizer_tennis_ball.pt`) produces in the loop. Select it with"
        " `predictor.cnn_weights: models/cnn_predictor_long_tennis_ball.pt` and"
        " `predictor.cnn_window: 30` (`examples/scenarios/tennis_ball_padded_long_cnn.yaml`)."),
    "cnn_predictor_bottle.pt": (
        "the paper's predictor retrained on bottle tracks",
        "The paper's predictor, its design and recipe unchanged (`cnn_predictor.md`), trained"
        " on tracks of the tumbling bottle that our cnn_mask localiser (the Piglet-trained"
        " segmenter, which finds the bottle: `localizer_comparison_bottle_piglet_networks.md`)"
        " produces in the loop, labelled with the crossings of the bottle's simulated flights"
        " (its attitude-dependent drag takes them away from any point-mass flight). The"
        " Piglet-trained predictor learnt Piglet's flight (colour + CNN caught 11/40 held-out"
        " bottles, 16-43 %, in the bare cup, `examples/results/objects_cnn`). Select it with"
        " `predictor.cnn_weights: models/cnn_predictor_bottle.pt`"
        " (`examples/scenarios/bottle_padded_cnn.yaml`)."),
    "cnn_predictor_long_bottle.pt": (
        "our long-window predictor retrained on bottle tracks",
        "Our long-window predictor's design and recipe (`cnn_predictor_long.md`: the paper's"
        " network with a 30-point window and standardised inputs), trained on tracks of the"
        " tumbling bottle that our cnn_mask localiser (the Piglet-trained segmenter) produces"
        " in the loop, labelled with the crossings of the bottle's simulated flights. Select"
        " it with `predictor.cnn_weights: models/cnn_predictor_long_bottle.pt` and"
        " `predictor.cnn_window: 30` (`examples/scenarios/bottle_padded_long_cnn.yaml`)."),
    "cnn_predictor_foam_ball.pt": (
        "the paper's predictor retrained on foam-ball tracks",
        "The paper's predictor, its design and recipe unchanged (`cnn_predictor.md`) but for"
        " the patience (below), trained on tracks of thrown foam balls that our cnn_mask"
        " localiser with the foam-ball segmenter (`cnn_mask_localizer_foam_ball.pt`) produces"
        " in the loop: the Piglet-trained predictor does not carry over to the ball's higher"
        " drag (k = 0.18 against Piglet's 0.060 1/m). Select it with `predictor.cnn_weights:"
        " models/cnn_predictor_foam_ball.pt` (`examples/scenarios/foam_ball_cnn.yaml`)."),
    "cnn_predictor_long_foam_ball.pt": (
        "our long-window predictor retrained on foam-ball tracks",
        "Our long-window predictor's design and recipe (`cnn_predictor_long.md`: the paper's"
        " network with a 30-point window and standardised inputs), trained on tracks of thrown"
        " foam balls that our cnn_mask localiser with the foam-ball segmenter"
        " (`cnn_mask_localizer_foam_ball.pt`) produces in the loop. Select it with"
        " `predictor.cnn_weights: models/cnn_predictor_long_foam_ball.pt` and"
        " `predictor.cnn_window: 30` (`examples/scenarios/foam_ball_long_cnn.yaml`)."),
}


# What was looked into after training (weights -> lines for the card's Training section).
TRACKS_PREDICTOR_NOTES = {
    "cnn_predictor_paper_lab.pt": [
        "- Trained with `--patience 0` (all 800 epochs), as the foam ball's predictor. With"
        " patience 100 it stopped at epoch 101 with its best at epoch 1 (validation 0.221,"
        " the training mean's 0.271; test 7.8 cm against the mean's 10.1): the validation"
        " loss rose to 0.272 by epoch 55 while the training loss fell, and came back below"
        " epoch 1's at epoch 186.",
        "- On the same 40 test throws of the paper's lab (`python"
        " benchmarks/predictor_cross_evaluation.py --data DIR --weights"
        " models/cnn_predictor.pt models/cnn_predictor_paper_lab.pt`), median error, all"
        " prefixes / 300 ms before the crossing / last prefix: this network 6.9 / 4.2 /"
        " 6.8 cm, the default lab's `cnn_predictor.pt` 9.1 / 7.2 / 11.4 cm, the paper's"
        " ballistic fit 61.5 / 42.1 / 39.0 cm.",
    ],
    "cnn_predictor_paper_lab_bottom_row.pt": [
        "- Trained with `--patience 0` (all 800 epochs), as the middle row's"
        " `cnn_predictor_paper_lab.pt`; unlike it, the validation loss never came back below"
        " epoch 1's, so the network kept is epoch 1's: the paper's recipe, run to its end.",
        "- On the 40 test throws of each lab (`python benchmarks/predictor_cross_evaluation.py"
        " --data BOTTOM MIDDLE --weights models/cnn_predictor_paper_lab.pt"
        " models/cnn_predictor_paper_lab_bottom_row.pt models/cnn_predictor.pt`), median"
        " error, all prefixes / 300 ms before the crossing / last prefix: in step at the"
        " bottom row this network 7.6 / 7.0 / 5.8 cm, the middle row's 23.5 / 35.1 / 17.0 cm,"
        " the default lab's 21.7 / 61.5 / 30.4 cm; in step at the middle row this network"
        " 7.9 / 7.6 / 6.8 cm against that lab's own 6.9 / 4.2 / 6.8 cm.",
    ],
    "cnn_predictor_foam_ball.pt": [
        "- Trained with `--patience 0` (all 800 epochs), not the 100 of the other paper-recipe"
        " predictors. With patience 100 it stopped at epoch 101 with its best at epoch 1"
        " (validation 0.222, the training mean's 0.223; test 10.6 cm against the mean's"
        " 11.0): the validation loss rose to 0.29 by epoch 8 while the training loss fell,"
        " and came back below epoch 1's at epoch 135. It was still falling at 800"
        " (0.146 at 500, 0.132 at 786).",
    ],
    "cnn_predictor_tennis_ball.pt": [
        "- Its validation loss was still falling when the 800 epochs ran out (best at epoch"
        " 772); the paper's recipe was kept, not lengthened.",
        "- Its last-prefix error (6.6 cm) is larger than 300 ms before the crossing (1.6 cm):"
        " the test tracks end a median 0.19 s before the crossing, all 40 on a radar point"
        " (median error by lead time: 2.2 cm at 0.3-0.5 s, 2.6 cm at 0.2-0.3 s, 3.7 cm at"
        " 0.1-0.2 s). That the ten-point window follows the noisier radar point is a guess,"
        " not tested.",
    ],
}


# Generation time of the trajectory datasets (by seed), as measured when they were made.
DATASET_MINUTES = {
    1: "about 33 minutes with 2 workers: 34 s a shard of 8 throws, timed on the last 16 of"
       " its 58 shards; the first 42 were made while other jobs shared the cores",
    31: "50 minutes with 2 workers, sharing the 2 cores with another generation",
    41: "39 minutes with 2 workers; for 13 of them a localisation dataset's worker shared"
        " the 2 cores",
    51: "64 minutes with 2 workers; for about 50 of them identify-flight, a closed-loop"
        " comparison and diagnostics shared the 2 cores",
    33: "24 minutes with 2 workers, sharing the 2 cores with the tests for part of it",
    61: "30 minutes with 2 workers",
}
# The scenario a dataset was made with, where it was not the default one (by seed).
DATASET_SCENARIOS = {33: "examples/scenarios/paper_lab.yaml",
                     41: "examples/scenarios/tennis_ball_padded.yaml",
                     51: "examples/scenarios/bottle_padded.yaml",
                     61: "examples/scenarios/foam_ball.yaml"}
BOTTOM_ROW_MINUTES = ("38 minutes with 2 workers in two runs: 20 of its 58 shards, then the"
                      " other 38 while a localisation dataset's worker shared the 2 cores")
# Datasets that share a seed with another one but not its scenario: the predictor's weights
# -> (the scenario, its generation time).
DATASETS_BY_WEIGHTS = {
    "cnn_predictor_paper_lab_bottom_row.pt": (
        "examples/scenarios/paper_lab_bottom_row.yaml", BOTTOM_ROW_MINUTES),
}


def _dataset_of(weights: str, seed: int) -> tuple[str, str]:
    """The scenario a predictor's trajectory dataset was made with and how long it took."""
    if weights in DATASETS_BY_WEIGHTS:
        return DATASETS_BY_WEIGHTS[weights]
    return DATASET_SCENARIOS.get(seed, ""), DATASET_MINUTES.get(seed, "")


def tracks_predictor_card(report: dict, weights: str) -> str:
    s, t = report["summary"], report["test"]
    title, intro = TRACKS_PREDICTORS[weights]
    datasets = s.get("datasets") or []
    data_lines = []
    for i, d in enumerate(datasets):
        splits = d["splits"]
        folder = "DIR" if len(datasets) == 1 else f"DIR{i + 1}"
        scenario, minutes = _dataset_of(weights, d["seed"])
        thrown = d.get("object", "piglet").replace("_", " ")
        data_lines.append(
            f"- `drake-catch dataset trajectories --out {folder} --localizer {d['localizer']}"
            f" --seed {d['seed']} --workers 2"
            + (f" --scenario {scenario}" if scenario else "")
            + f"`: {splits['train']} / {splits['validation']} / {splits['test']} throws of"
            f" {'the ' + thrown if thrown != 'piglet' else 'Piglet'} from 4.5-7 m, each"
            f" simulated in the full cell with the {d['localizer']} localiser, the radar filter"
            " and the track, the arm on the oracle"
            + (f" ({minutes})." if minutes else "."))
    lines = [
        f"# Model card: {title} (`{weights}`)",
        "",
        intro,
        "",
        "## Data",
        "",
        *data_lines,
        f"- Training tracks augmented five times with random X/Y shifts of whole tracks (std"
        f" 15 cm): {s['augmented_train_tracks']} tracks.",
        "",
        "## Training",
        "",
        _predictor_command(s, weights, len(datasets)),
        "",
        *_training_lines(s),
        *([f"- Its validation loss was lowest after epoch {s['best_epoch']} and did not fall"
           f" again in {s['epochs_trained'] - s['best_epoch']} epochs while the training loss"
           " kept falling (on the shifted copies too, which keep it above the validation"
           " loss): what it learns after that does not carry over to unseen throws."]
          if s["best_epoch"] <= 3 else []),
        *TRACKS_PREDICTOR_NOTES.get(weights, []),
        f"- The learning curve: `{weights[:-3]}.png`; everything measured: `{weights[:-3]}.json`.",
        "",
        f"## Test metrics (the test throws of its dataset{'s' if len(datasets) > 1 else ''},"
        f" {t['tracks']} tracks)",
        "",
        *_predictor_table(t),
    ]
    thrown = s.get("object", "piglet")
    cross = _cross_evaluation("predictor_cross_evaluation.md" if thrown == "piglet"
                              else f"predictor_cross_evaluation_{thrown}.md")
    if cross.is_file():
        where = ("every dataset's test throws" if thrown == "piglet"
                 else f"the {thrown.replace('_', ' ')} dataset's test throws")
        lines += ["", f"## Every predictor on {where}"
                  f" (`benchmarks/predictor_cross_evaluation.py`, `{cross.name}`)",
                  "", *cross.read_text().strip().splitlines()]
    scenario = _dataset_of(weights, datasets[0]["seed"])[0] if datasets else ""
    cup = "padded" if "padded" in scenario else "bare"
    lines += [
        "",
        "## Limits",
        "",
        ("- Trained on tracks of the default sensors and mounting" if thrown == "piglet"
         and not scenario else f"- Trained on tracks of the sensors of `{scenario}`"
         if thrown == "piglet" else
         f"- Trained on {thrown.replace('_', '-')} tracks only, of the default sensors in the"
         f" {cup} cup's scenario")
        + ", the arm on the oracle (the loop's camera sees the arm where the oracle puts it);"
        " 4.5-7 m throws aimed near the basket's home.",
        "",
    ]
    return "\n".join(lines)


def _trained(weights_files):
    """(weights, its training report, its card's path) for each file that has a report."""
    for weights in weights_files:
        report = MODELS / weights.replace(".pt", ".json")
        if report.is_file():
            yield weights, json.loads(report.read_text()), MODELS / weights.replace(".pt", ".md")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--accuracy", type=Path, help="JSON from benchmarks/cnn_accuracy.py")
    parser.add_argument("--comparison", type=Path, nargs="*", default=[
        _comparison("localizer_comparison.json"),
        _comparison("localizer_comparison_lab_conditions.json")],
                        help="JSON reports of drake-catch evaluate-localizers")
    args = parser.parse_args()
    fresh = json.loads(args.accuracy.read_text()) if args.accuracy else {}
    localizer = json.loads((MODELS / "cnn_localizer.json").read_text())
    predictor = json.loads((MODELS / "cnn_predictor.json").read_text())
    (MODELS / "cnn_localizer.md").write_text(localizer_card(localizer, fresh.get("localizer")))
    (MODELS / "cnn_predictor.md").write_text(predictor_card(predictor, fresh.get("predictor")))
    segmenter = json.loads((MODELS / "cnn_mask_localizer.json").read_text())
    comparisons = [json.loads(path.read_text()) for path in args.comparison if path.is_file()]
    (MODELS / "cnn_mask_localizer.md").write_text(segmenter_card(segmenter, comparisons))
    object_cards = []
    for weights, trained, card in _trained(OBJECT_SEGMENTERS):
        on_its_frames = _comparison(f"localizer_comparison_{trained['summary']['object']}.json")
        own = [json.loads(on_its_frames.read_text())] if on_its_frames.is_file() else []
        card.write_text(segmenter_card(trained, own, weights))
        object_cards.append(card.name)
    for weights, report, card in _trained(OBJECT_LOCALIZERS):
        card.write_text(object_localizer_card(report, weights))
        object_cards.append(card.name)
    long = json.loads((MODELS / "cnn_predictor_long.json").read_text())
    (MODELS / "cnn_predictor_long.md").write_text(long_predictor_card(long))
    written = ["cnn_localizer.md", "cnn_mask_localizer.md", *object_cards, "cnn_predictor.md",
               "cnn_predictor_long.md"]
    for weights, report, card in _trained(PAPER_LAB_LOCALIZERS):
        card.write_text(paper_lab_localizer_card(report, weights))
        written.append(card.name)
    for weights, report, card in _trained(TRACKS_PREDICTORS):
        card.write_text(tracks_predictor_card(report, weights))
        written.append(card.name)
    print("wrote models/" + ", ".join(written))


if __name__ == "__main__":
    main()
