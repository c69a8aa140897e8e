"""`drake-catch dataset localization`: frames, labels against ground truth, resume after a kill."""

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from pydrake.math import RigidTransform

from drake_catch.commands import main
from drake_catch.learning.shards import load_split, read_manifest
from drake_catch.scenario import DepthCameraConfig
from tests.cli_runner import assert_refused

pytestmark = pytest.mark.slow  # rendered datasets: CI's slow stage

SPLITS = ("train", "validation", "test")
SEED = 5


def _all(folder):
    parts = [load_split(folder, split, "localization") for split in SPLITS]
    return {key: np.concatenate([p[key] for p in parts]) for key in parts[0]}


@pytest.fixture(scope="module")
def small_dataset(tmp_path_factory):
    folder = tmp_path_factory.mktemp("localization")
    assert main(["dataset", "localization", "--out", str(folder), "--samples", "24",
                 "--seed", str(SEED), "--quiet"]) == 0
    return folder


def test_split_shapes_and_manifest(small_dataset):
    manifest = read_manifest(small_dataset)
    # The paper's proportions (5437/376/483), at least one frame per split.
    assert manifest["complete"] and manifest["splits"] == {"train": 21, "validation": 1,
                                                           "test": 2}
    data = _all(small_dataset)
    assert data["colour"].shape == (24, 120, 160, 3) and data["colour"].dtype == np.uint8
    assert data["depth_mm"].shape == (24, 120, 160) and data["depth_mm"].dtype == np.uint16
    assert data["label_C"].shape == (24, 3)
    assert len(set(data["environment"].tolist())) > 1  # several lab conditions
    assert 0 < data["truth_present"].sum() < 24  # frames with and without Piglet


def test_truth_labels_match_the_geometry(small_dataset):
    manifest = read_manifest(small_dataset)
    data = _all(small_dataset)
    X_PC = RigidTransform(np.array(manifest["config"]["X_PC_true"]))
    camera = DepthCameraConfig()
    scale = 160 / camera.width
    present = data["truth_present"]
    np.testing.assert_array_equal(present, data["label_present"])
    for i in np.nonzero(present)[0]:
        p_C = X_PC.inverse() @ data["truth_P"][i].astype(float)
        np.testing.assert_allclose(data["label_C"][i], p_C, atol=1e-4)
        # The stored depth where Piglet's centre projects is its front surface:
        # 0-12 cm nearer than the centre (its body radius is 5 cm, head and ears more).
        u = (camera.focal_px * p_C[0] / p_C[2] + camera.cx_px) * scale
        v = (camera.focal_px * p_C[1] / p_C[2] + camera.cy_px) * scale
        window = data["depth_mm"][i, int(v) - 1:int(v) + 2, int(u) - 1:int(u) + 2] / 1000.0
        window = window[window > 0]
        if len(window):
            assert -0.05 < p_C[2] - np.median(window) < 0.12
        # The stored mask covers Piglet where its centre projects, and about as many
        # pixels as the label image showed (at 1/16 of the area).
        rows, cols = np.nonzero(data["mask"][i] > 127)
        if rows.min() > 0 and cols.min() > 0 and rows.max() < 119 and cols.max() < 159:
            assert np.hypot(rows.mean() - v, cols.mean() - u) < 3.0
        assert 0.7 < data["mask"][i].sum() / 255.0 / (data["visible_px"][i] * scale**2) < 1.3
    assert (data["visible_px"][~present] < 40).all()
    assert (data["mask"][~present].astype(float).sum(axis=(1, 2)) / 255.0 < 40 * scale**2).all()
    assert np.isnan(data["label_C"][~present]).all()


def test_colour_filter_labels_follow_the_colour_filter(tmp_path, small_dataset):
    assert main(["dataset", "localization", "--out", str(tmp_path), "--samples", "6",
                 "--seed", str(SEED), "--labels", "colour", "--quiet"]) == 0
    colour = _all(tmp_path)
    truth = {k: v[:6] for k, v in _all(small_dataset).items()}  # the same six frames
    np.testing.assert_array_equal(colour["truth_P"], truth["truth_P"])
    found = np.isfinite(colour["colour_filter_P"]).all(axis=1)
    np.testing.assert_array_equal(colour["label_present"], found)
    np.testing.assert_array_equal(colour["label_P"][found], colour["colour_filter_P"][found])
    error = np.linalg.norm(colour["colour_filter_P"][found] - colour["truth_P"][found], axis=1)
    # Measured on these six frames: 6.1-9.7 cm, median 6.7 cm (the filter sees the toy's
    # surface, the camera's calibration error moves it).
    assert (error < 1.25 * 0.097).all() and np.median(error) < 1.25 * 0.067


def test_killed_generation_resumes_to_the_same_frames(tmp_path, small_dataset):
    out = tmp_path / "killed"
    command = [sys.executable, "-m", "drake_catch", "dataset", "localization", "--out",
               str(out), "--samples", "9", "--seed", str(SEED), "--shard-size", "1", "--quiet"]
    process = subprocess.Popen(command, start_new_session=True)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        try:
            if len(json.loads((out / "manifest.json").read_text())["shards"]) >= 2:
                break
        except (OSError, ValueError):
            pass
        time.sleep(0.02)
    os.killpg(process.pid, signal.SIGKILL)
    process.wait()
    manifest = read_manifest(out)
    assert not manifest["complete"] and 2 <= len(manifest["shards"]) < 9
    kept = {name: (out / name).read_bytes() for name in manifest["shards"]}
    assert main(["dataset", "localization", "--out", str(out), "--samples", "9", "--seed",
                 str(SEED), "--shard-size", "1", "--quiet"]) == 0
    for name, data in kept.items():
        assert (out / name).read_bytes() == data
    resumed, reference = _all(out), {k: v[:9] for k, v in _all(small_dataset).items()}
    assert read_manifest(out)["complete"] and len(resumed["sample_seed"]) == 9
    for key in ("sample_seed", "truth_P", "label_present", "environment"):
        np.testing.assert_array_equal(resumed[key], reference[key])
    # Same frames, rendered in another process.
    difference = np.abs(resumed["colour"].astype(int) - reference["colour"].astype(int))
    assert np.percentile(difference, 99) <= 2


def test_resume_with_other_settings_is_refused(small_dataset, capsys):
    code = main(["dataset", "localization", "--out", str(small_dataset), "--samples", "24",
                 "--seed", "6", "--quiet"])
    assert_refused(code, capsys.readouterr().err,
                   "manifest.json: holds a dataset with another config")


def test_localizer_augmentation_mirrors_the_label_with_the_frame(small_dataset):
    import torch

    from drake_catch.learning.training import LocalizerTask
    task = LocalizerTask(small_dataset, augment=True)
    split = task.splits["train"]
    index = torch.arange(len(split.inputs))
    inputs, targets = task.training_batch(split, index, np.random.default_rng(3))
    camera = task.config["camera"]
    f, cx, width = camera["focal_px"], camera["cx_px"], camera["width"]
    std, mean = task.target_std, task.target_mean
    mirrored = 0
    for i in range(len(index)):
        original, depth = split.inputs[i], inputs[i, 3]
        flipped = torch.equal(depth, original[3].flip(-1))
        assert flipped or torch.equal(depth, original[3])  # depth is never re-lit
        assert 0.0 <= float(inputs[i, :3].min()) and float(inputs[i, :3].max()) <= 1.0
        before = split.targets[i].numpy().astype(np.float64)
        after = targets[i].numpy().astype(np.float64)
        np.testing.assert_array_equal(after[1:], before[1:])  # y, z and presence kept
        if before[3] < 0.5:
            continue
        x, _, z = before[:3] * std + mean
        x_after = after[0] * std[0] + mean[0]
        if flipped and not torch.equal(original[3], original[3].flip(-1)):
            mirrored += 1
            u = f * x / z + cx  # the pixel column Piglet's centre projects to
            assert f * x_after / z + cx == pytest.approx(width - 1 - u, abs=1e-3)
        else:
            assert x_after == pytest.approx(x, abs=1e-6)
    assert mirrored >= 3  # about half of the frames with Piglet


def test_panels_keep_out_of_each_objects_hue_range_under_every_lamp():
    import colorsys

    from drake_catch.learning.render_rig import (
        HUE_CLEARANCE_CV,
        PIGLET_PANEL_HUES_DEG,
        SATURATION_CLEARANCE_CV,
        _lamp_rgb,
        sample_environment,
    )
    from drake_catch.scenario.objects import OBJECTS

    tints = [np.array(_lamp_rgb(k)) for k in (2700.0, 6500.0)] + [np.ones(3)]
    for thrown in OBJECTS.values():
        rng = np.random.default_rng(3)
        panels = [panel for _ in range(40) for panel in sample_environment(
            rng, thrown.hsv_lower, thrown.hsv_upper).panels]
        coloured = [p.rgba[:3] for p in panels if colorsys.rgb_to_hsv(*p.rgba[:3])[1] > 0]
        assert len(coloured) > 100, thrown.name
        if thrown.name == "piglet":  # the arc its datasets were made with
            hues_deg = np.array([360.0 * colorsys.rgb_to_hsv(*rgb)[0] for rgb in coloured])
            assert ((PIGLET_PANEL_HUES_DEG[0] <= hues_deg)
                    & (hues_deg <= PIGLET_PANEL_HUES_DEG[1])).all()
            continue
        for rgb in coloured:
            for tint in tints:
                hue, saturation, _ = colorsys.rgb_to_hsv(*(np.array(rgb) * tint))
                hue_cv, low, high = 180.0 * hue, thrown.hsv_lower[0], thrown.hsv_upper[0]
                outside = 0.0 if low <= hue_cv <= high else min(
                    (low - hue_cv) % 180.0, (hue_cv - high) % 180.0)
                assert (outside >= HUE_CLEARANCE_CV - 1 or 255.0 * saturation
                        < thrown.hsv_lower[1] - SATURATION_CLEARANCE_CV + 1), (thrown.name, rgb)


def test_another_object_gets_its_own_frames_and_colour_labels(tmp_path):
    from drake_catch.scenario.objects import OBJECTS

    scenario = tmp_path / "tennis_ball.yaml"
    scenario.write_text("throw:\n  object: tennis_ball\n")
    out = tmp_path / "tennis_ball"
    assert main(["dataset", "localization", "--out", str(out), "--samples", "12", "--seed",
                 str(SEED), "--scenario", str(scenario), "--quiet"]) == 0
    manifest = read_manifest(out)
    assert manifest["config"]["object"] == "tennis_ball"
    data = _all(out)
    X_PC = RigidTransform(np.array(manifest["config"]["X_PC_true"]))
    camera = DepthCameraConfig()
    radius_m = 0.0335  # the ITF ball's, models/tennis_ball.sdf
    seen, errors = 0, []
    for i in np.nonzero(data["truth_present"])[0]:
        x, y, z = X_PC.inverse() @ data["truth_P"][i].astype(float)
        u, v = camera.focal_px * x / z + camera.cx_px, camera.focal_px * y / z + camera.cy_px
        disc_px = np.pi * (camera.focal_px * radius_m / z) ** 2
        if 30 < u < camera.width - 30 and 30 < v < camera.height - 30:
            # Its whole disc is in view, with the ball's size: Piglet would cover ~9x.
            assert 0.6 < data["visible_px"][i] / disc_px < 1.4
            seen += 1
            # The colour filter with the ball's yellow range finds it.
            errors.append(np.linalg.norm(data["colour_filter_P"][i] - data["truth_P"][i]))
    # Measured: 10 frames with the whole ball in view, 4.2-8.7 cm off, median 5.4 cm.
    assert seen >= 0.75 * 10
    assert max(errors) < 1.25 * 0.087 and np.median(errors) < 1.25 * 0.054
    assert OBJECTS["tennis_ball"].hsv_lower[0] == 27  # the range the scenario applied


def test_the_label_check_drops_frames_from_training_and_validation_only(small_dataset):
    from drake_catch.learning.training import LocalizerTask

    # Truth labels always succeed: nothing is dropped, and no split changes.
    plain = LocalizerTask(small_dataset)
    checked = LocalizerTask(small_dataset, label_check_m=0.001)
    assert checked.dropped_by_check == {"train": 0, "validation": 0}
    for name in ("train", "validation", "test"):
        assert len(checked.splits[name].inputs) == len(plain.splits[name].inputs)


def test_the_cli_refuses_a_label_check_that_is_not_a_distance(small_dataset, tmp_path, capsys):
    code = main(["train", "localizer", "--data", str(small_dataset), "--weights",
                 str(tmp_path / "w.pt"), "--label-check-m", "0", "--epochs", "1", "--quiet"])
    assert_refused(code, capsys.readouterr().err, "label_check_m = 0.0: expected a distance > 0 m")
    assert not (tmp_path / "w.pt").exists()
