"""The segmenting localiser (cnn_mask): its network, its geometry, its training, its CLI."""

import json

import numpy as np
import pytest
import torch

from drake_catch.commands import main
from drake_catch.contracts import CameraFrame, Detection, NoDetection, OutOfViewFrame
from drake_catch.learning.shards import read_manifest, sha256
from drake_catch.learning.training import TrainingOptions, train_network
from drake_catch.networks.architectures import SegmenterNet
from drake_catch.networks.weights import DEFAULT_WEIGHTS, WeightsError, load_weights
from drake_catch.perception.cnn_mask_localizer import (
    CnnMaskLocalizer,
    front_cluster,
    strongest_blob,
)
from drake_catch.scenario import DepthCameraConfig, PerceptionConfig
from drake_catch.world.mounting import believed_pose, camera_mount
from tests.cli_runner import assert_refused


def test_segmenter_keeps_the_input_resolution_and_refuses_odd_sizes():
    net = SegmenterNet(120, 160)
    assert net(torch.zeros(2, 4, 120, 160)).shape == (2, 1, 120, 160)
    assert net(torch.zeros(1, 4, 64, 64)).shape == (1, 1, 64, 64)  # crops, as in training
    with pytest.raises(ValueError, match="multiple of 8"):
        SegmenterNet(100, 160)


def test_the_strongest_blob_wins_and_an_empty_map_gives_none():
    probability = np.zeros((20, 30))
    probability[2:4, 2:4] = 0.9  # 4 pixels
    probability[10:14, 10:15] = 0.7  # 20 pixels: more probability in all
    blob = strongest_blob(probability, 0.5)
    assert blob.sum() == 20 and blob[12, 12] and not blob[3, 3]
    assert strongest_blob(np.full((20, 30), 0.4), 0.5) is None


def test_the_front_cluster_drops_the_background_behind_the_toy():
    camera = DepthCameraConfig()
    rng = np.random.default_rng(0)
    toy = np.column_stack([rng.normal(0, 0.03, (60, 2)), rng.normal(5.0, 0.05, 60)])
    wall = np.column_stack([rng.normal(0, 0.03, (30, 2)), np.full(30, 8.2)])
    kept = front_cluster(np.vstack([toy, wall]), camera)
    assert len(kept) == 60 and kept[:, 2].max() < 5.5


def _localizer(perception=None):
    camera = DepthCameraConfig()
    X_PC = believed_pose(camera_mount(camera), camera.calibration_error)
    return CnnMaskLocalizer(perception or PerceptionConfig(), camera, X_PC), camera, X_PC


def test_a_marked_blob_is_back_projected_with_the_depth_image(monkeypatch):
    """The geometry without the network: a disc marked at a known pixel and depth."""
    localizer, camera, X_PC = _localizer()
    depth = np.full((camera.height, camera.width), 8.0, np.float32)  # the far wall
    rows, cols = np.mgrid[:camera.height, :camera.width]
    disc = (rows - 200) ** 2 + (cols - 400) ** 2 <= 20**2
    depth[disc] = 4.0
    colour = np.zeros((camera.height, camera.width, 3), np.uint8)
    probability = np.zeros((120, 160), np.float32)
    small = ((rows[::4, ::4] - 200) ** 2 + (cols[::4, ::4] - 400) ** 2) <= 22**2
    probability[small] = 0.95  # a little larger than the disc: edges overlap the wall
    monkeypatch.setattr(localizer, "probability", lambda frame: probability)
    detection = localizer.locate(CameraFrame(0.5, 3, colour, depth))
    assert isinstance(detection, Detection)
    p_C = X_PC.inverse() @ np.asarray(detection.position_m)
    expected = np.array([(400 - camera.cx_px) * 4.0 / camera.focal_px,
                         (200 - camera.cy_px) * 4.0 / camera.focal_px, 4.0])
    np.testing.assert_allclose(p_C, expected, atol=0.01)
    assert detection.capture_time_s == 0.5
    assert detection.sensor_position_m is not None  # a surface point, like the colour filter's
    monkeypatch.setattr(localizer, "probability", lambda frame: np.zeros((120, 160)))
    assert isinstance(localizer.locate(CameraFrame(0.5, 3, colour, depth)), NoDetection)


def test_frames_it_cannot_use_give_no_detection():
    localizer, camera, _ = _localizer()
    assert isinstance(localizer.locate(OutOfViewFrame(0.2, 1)), NoDetection)
    broken = CameraFrame(0.1, 0, np.zeros((4, 4, 3), np.uint8), np.full((4, 5), np.nan))
    assert localizer.locate(broken).reason == "unusable image"


def test_weights_of_another_network_are_refused_in_one_line(tmp_path):
    with pytest.raises(WeightsError, match="holds a localizer network; expected a segmenter"):
        load_weights(DEFAULT_WEIGHTS["localizer"], "segmenter", [4, 120, 160])
    perception = PerceptionConfig(cnn_mask_weights=str(tmp_path / "missing.pt"))
    with pytest.raises(WeightsError, match="missing.pt: no such file"):
        _localizer(perception)


def test_the_cli_refuses_wrong_weights_for_cnn_mask(capsys):
    code = main(["simulate", "--localizer", "cnn_mask", "--predictor", "ekf",
                 "--localizer-weights", str(DEFAULT_WEIGHTS["predictor"])])
    assert_refused(code, capsys.readouterr().err,
                   "holds a predictor network; expected a segmenter")


@pytest.fixture(scope="module")
def plain_frames(tmp_path_factory):
    folder = tmp_path_factory.mktemp("plain_frames")
    assert main(["dataset", "localization", "--out", str(folder), "--samples", "48",
                 "--seed", "7", "--environments", "0", "--quiet"]) == 0
    return folder


@pytest.mark.slow
def test_a_short_training_finds_piglet_better_than_the_constant_answer(plain_frames, tmp_path):
    out = tmp_path / "segmenter.pt"
    options = TrainingOptions(epochs=60, learning_rate=3e-3, threads=1, show_progress=False,
                              batch_size=8)
    report = train_network("segmenter", plain_frames, out, options)
    summary = report["summary"]
    # 41 frames, 300 steps: the loss (cross-entropy + Dice) falls from about 1.0 to 0.15.
    assert summary["best_validation_loss"] < 0.4 * summary["validation_loss_of_training_mean"]
    metrics = json.loads(out.with_suffix(".json").read_text())["test"]
    assert metrics["frames"] == 4 and metrics["frames_with_piglet"] == 2
    assert metrics["mean_iou_with_piglet"] > 0.5
    assert metrics["median_centroid_error_px"] < 1.5
    model, metadata = load_weights(out, "segmenter", [4, 120, 160])
    assert metadata["output"] == "piglet_logit_per_pixel"
    assert metadata["object"] == summary["object"] == "piglet"
    assert metadata["camera"]["focal_px"] == DepthCameraConfig().focal_px


def test_a_dataset_without_masks_is_refused_by_name(plain_frames, tmp_path, capsys):
    old = tmp_path / "old"
    old.mkdir()
    manifest = read_manifest(plain_frames)
    for path in plain_frames.iterdir():
        if path.suffix != ".npz":
            continue
        arrays = dict(np.load(path))
        arrays.pop("mask")
        np.savez_compressed(old / path.name, **arrays)
    # A dataset written before masks: the same manifest, with the new shards' checksums.
    for name, entry in manifest["shards"].items():
        entry["sha256"] = sha256(old / name)
    (old / "manifest.json").write_text(json.dumps(manifest))
    code = main(["train", "segmenter", "--data", str(old), "--weights", str(tmp_path / "s.pt"),
                 "--epochs", "1", "--quiet"])
    assert_refused(code, capsys.readouterr().err, "carry no Piglet mask")


def test_evaluate_localizers_writes_its_report_and_refuses_a_long_exposure(tmp_path, capsys):
    out = tmp_path / "comparison.json"
    assert main(["evaluate-localizers", "--out", str(tmp_path), "--name", "comparison",
                 "--samples", "4", "--seed", "3", "--exposures-ms", "0", "20", "--quiet"]) == 0
    report = json.loads(out.read_text())
    assert [r["exposure_s"] for r in report["results"]] == [0.0, 0.02]
    assert set(report["results"][0]["localizers"]) == {"colour", "cnn", "cnn_mask"}
    assert report["results"][0]["median_blur_px"] == 0.0
    assert "| cnn_mask |" in out.with_suffix(".md").read_text()
    capsys.readouterr()
    code = main(["evaluate-localizers", "--out", str(tmp_path), "--exposures-ms", "40"])
    error = capsys.readouterr().err.strip()
    assert code == 2 and "--exposures-ms 40: expected less than the frame period" in error
