"""`drake-catch train`: the paper's recipe (MSE, Adam, lr 1e-4, 200 epochs), resumable.

Each epoch ends with a checkpoint (model, optimiser, history, best model so far) at
`<out>.checkpoint.pt`; a later run with the same data and options resumes from it, so a
long training can be spread over several sessions (`--time-limit-min`). The model with
the lowest validation loss is the one written to `<out>`, with the learning curve
(`<out>.png`) and the test metrics next to the baselines (`<out>.json`).

Losses: the predictor's is the paper's MSE on the crossing (X, Y), normalised by the
training set's spread. The localiser's is the MSE on normalised (x, y, z) of frames
that show Piglet plus a binary cross-entropy on the presence output (our addition: the
paper's network always answers a position). The segmenter's (ours): see
`learning/segmentation.py`.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import time
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np
import torch
from pydrake.math import RigidTransform
from torch import nn
from tqdm import tqdm

from drake_catch.learning import localization_data, trajectory_data
from drake_catch.learning.errors import DatasetError
from drake_catch.learning.evaluation import (
    localizer_metrics,
    localizer_outputs,
    predictor_metrics,
)
from drake_catch.learning.segmentation import COLOUR_GAIN, SegmenterTask
from drake_catch.learning.shards import load_splits, read_manifest
from drake_catch.learning.trajectory_data import (
    add_camera_noise,
    augment_with_shifts,
    prefix_samples,
)
from drake_catch.networks.preprocess import network_input
from drake_catch.networks.track_features import (
    FEATURES,
    WINDOW,
    input_statistics,
    normalise_windows,
)
from drake_catch.networks.weights import build_network, load_weights, save_weights
from drake_catch.scenario import DepthCameraConfig, PredictorConfig
from drake_catch.world.mounting import camera_mount

AUGMENT_COPIES = 5
AUGMENT_SHIFT_STD_M = (0.15, 0.15)


@dataclass
class TrainingOptions:
    epochs: int = 200
    batch_size: int | None = None
    learning_rate: float = 1e-4
    seed: int = 0
    patience: int = 0
    time_limit_min: float | None = None
    threads: int | None = None
    show_progress: bool = True
    # Predictor: also train on tracks whose camera points carry this localiser's errors.
    camera_noise_from: Path | None = None
    # Start from these weights (fine-tuning) instead of a random initialisation.
    init_from: Path | None = None
    # Predictor: track points per input window (the paper's 10), and whether to
    # standardise its features (ours; the paper's network sees raw metres and seconds).
    window: int = WINDOW
    normalise_inputs: bool = False
    # Localiser: mirror frames left-right and re-light them at random (ours).
    augment: bool = False
    # Localiser on colour labels: train and validate only on frames where the colour
    # filter succeeded, as a labeller checking its answer would keep them: it found
    # Piglet where Piglet is in view (and nothing where not), within this distance [m].
    label_check_m: float | None = None


@dataclass
class Split:
    inputs: torch.Tensor
    targets: torch.Tensor  # normalised; localiser: (x, y, z, present)


class WholeSampleBatches:
    """Tasks that train on whole stored samples, as they are."""

    eval_batch = 256

    @staticmethod
    def training_batch(split: Split, index: torch.Tensor, generator: np.random.Generator
                       ) -> tuple[torch.Tensor, torch.Tensor]:
        return split.inputs[index], split.targets[index]


def label_succeeded(arrays: dict[str, np.ndarray], tolerance_m: float) -> np.ndarray:
    """Frames whose label a labeller checking it would keep (`label_check_m`).

    The label agrees with the truth on whether Piglet is in view and, where it is, lies
    within `tolerance_m` of Piglet's true centre (paper frame).
    """
    truth_present = arrays["truth_present"].astype(bool)
    label_present = arrays["label_present"].astype(bool)
    error = np.linalg.norm(np.nan_to_num(arrays["label_P"].astype(float) - arrays["truth_P"]),
                           axis=1)
    return (truth_present == label_present) & (~truth_present | (error <= tolerance_m))


class LocalizerTask(WholeSampleBatches):
    network = "localizer"
    default_batch = 32

    def __init__(self, data: Path, augment: bool = False, label_check_m: float | None = None):
        manifest = read_manifest(data)
        self.config = manifest["config"]
        self.augment = augment
        splits = load_splits(data, localization_data.KIND)
        self.dropped_by_check = {}
        if label_check_m is not None:
            for name in ("train", "validation"):
                keep = label_succeeded(splits[name], label_check_m)
                self.dropped_by_check[name] = int((~keep).sum())
                splits[name] = {key: value[keep] for key, value in splits[name].items()}
        self.test_arrays = splits["test"]
        self.validation_arrays = splits["validation"]
        train = splits["train"]
        present = train["label_present"].astype(bool)
        if not present.any():
            raise DatasetError(f"{data}: no training frame shows Piglet")
        labels = train["label_C"][present].astype(np.float64)
        self.target_mean = labels.mean(axis=0)
        self.target_std = np.maximum(labels.std(axis=0), 1e-3)
        self.input_shape = [4, int(self.config["height"]), int(self.config["width"])]
        self.splits = {name: self._split(arrays) for name, arrays in splits.items()}
        self.X_PC_believed = RigidTransform(np.array(self.config["X_PC_believed"]))

    def _split(self, arrays) -> Split:
        inputs = torch.from_numpy(network_input(arrays["colour"], arrays["depth_mm"]))
        present = arrays["label_present"].astype(np.float32)
        position = np.nan_to_num((arrays["label_C"] - self.target_mean) / self.target_std)
        return Split(inputs, torch.from_numpy(
            np.column_stack([position, present]).astype(np.float32)))

    def training_batch(self, split: Split, index: torch.Tensor, generator: np.random.Generator
                       ) -> tuple[torch.Tensor, torch.Tensor]:
        """The frames `index`; with augment, half mirrored left-right and all re-lit.

        A mirrored frame shows Piglet at u' = W - 1 - u, so its camera-frame position is
        x' = -x + z (W - 1 - 2 cx) / f (exact for a pinhole; area resizing commutes with
        the mirror), and y, z and presence are unchanged.
        """
        inputs, targets = split.inputs[index], split.targets[index]  # copies: safe to edit
        if not self.augment:
            return inputs, targets
        count = len(index)
        gain = torch.from_numpy(generator.uniform(1 - COLOUR_GAIN, 1 + COLOUR_GAIN, (count, 3))
                                .astype(np.float32))
        inputs[:, :3] = (inputs[:, :3] * gain[:, :, None, None]).clamp(0.0, 1.0)
        mirror = torch.from_numpy(generator.uniform(size=count) < 0.5)
        if mirror.any():
            camera = self.config["camera"]
            offset = (camera["width"] - 1 - 2 * camera["cx_px"]) / camera["focal_px"]
            mean, std = (torch.tensor(v, dtype=torch.float32)
                         for v in (self.target_mean, self.target_std))
            x = targets[mirror, 0] * std[0] + mean[0]
            z = targets[mirror, 2] * std[2] + mean[2]
            targets[mirror, 0] = (-x + z * offset - mean[0]) / std[0]
            inputs[mirror] = inputs[mirror].flip(-1)
        return inputs, targets

    def constant_output(self, split: Split) -> torch.Tensor:
        """The training mean position, and presence at the training rate."""
        constant = torch.zeros_like(split.targets)
        rate = float(self.splits["train"].targets[:, 3].mean().clamp(1e-4, 1 - 1e-4))
        constant[:, 3] = math.log(rate / (1 - rate))
        return constant

    @staticmethod
    def loss(output: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
        present = target[:, 3]
        squared = ((output[:, :3] - target[:, :3]) ** 2).mean(dim=1)
        position = (squared * present).sum() / present.sum().clamp(min=1.0)
        return position + nn.functional.binary_cross_entropy_with_logits(output[:, 3], present)

    def metadata(self) -> dict:
        camera = self.config["camera"]
        return {"target_mean": self.target_mean.tolist(), "target_std": self.target_std.tolist(),
                "output_frame": "camera", "labels": self.config["labels"],
                "object": self.config.get("object", "piglet"),
                "camera": {k: camera[k] for k in ("width", "height", "focal_px", "cx_px",
                                                  "cy_px")}}

    def fitted_metadata(self, model, metadata) -> dict:
        """The residual covariance on the validation frames that show Piglet (camera frame)."""
        arrays = self.validation_arrays
        positions, presence = localizer_outputs(model, metadata, arrays["colour"],
                                                arrays["depth_mm"])
        keep = arrays["label_present"].astype(bool) & (presence >= 0.5)
        if keep.sum() < 4:
            return {}
        residual = positions[keep] - arrays["label_C"][keep]
        return {"residual_covariance_C": np.cov(residual.T.astype(np.float64)).tolist()}

    def test_metrics(self, model, metadata) -> dict:
        return localizer_metrics(model, metadata, self.test_arrays, self.X_PC_believed,
                                 self.target_mean)


class PredictorTask(WholeSampleBatches):
    network = "predictor"
    default_batch = 256

    def __init__(self, data: list[Path], seed: int, camera_noise_from: Path | None = None,
                 window: int = WINDOW, normalise_inputs: bool = False):
        self.min_points = PredictorConfig().min_points
        self.window = window
        arrays = trajectory_data.load_combined_splits(data)
        self.datasets = [trajectory_data.dataset_summary(folder) for folder in data]
        names = ", ".join(str(folder) for folder in data)
        train = arrays["train"]
        augmented = augment_with_shifts(train["points"], train["length"],
                                        train["intercept_xy_m"], train["arrival_time_s"],
                                        AUGMENT_COPIES, AUGMENT_SHIFT_STD_M, seed)
        self.camera_noise_from = str(camera_noise_from) if camera_noise_from else None
        if camera_noise_from is not None:
            covariance = localizer_covariance_P(camera_noise_from)
            augmented = (add_camera_noise(augmented[0], augmented[1], covariance, 2, seed),
                         *augmented[1:])
        samples = {"train": prefix_samples(*augmented, self.min_points, window)}
        for name in ("validation", "test"):
            a = arrays[name]
            samples[name] = prefix_samples(a["points"], a["length"], a["intercept_xy_m"],
                                           a["arrival_time_s"], self.min_points, window)
        if len(samples["train"].targets) == 0:
            raise DatasetError(f"{names}: no training track has {self.min_points} points "
                               "before its crossing")
        self.train_tracks = int(len(augmented[0]))
        self.test_points = arrays["test"]["points"]
        self.test_samples = samples["test"]
        self.target_mean = samples["train"].targets.mean(axis=0).astype(np.float64)
        self.target_std = np.maximum(samples["train"].targets.std(axis=0), 1e-3)
        self.input_shape = [window, FEATURES]
        self.input_normalisation = {}
        if normalise_inputs:
            mean, std = input_statistics(samples["train"].inputs)
            self.input_normalisation = {"input_mean": mean.tolist(), "input_std": std.tolist()}
            samples = {name: replace(s, inputs=normalise_windows(s.inputs, mean, std))
                       for name, s in samples.items()}
        self.splits = {name: Split(torch.from_numpy(s.inputs), torch.from_numpy(
            ((s.targets - self.target_mean) / self.target_std).astype(np.float32)))
            for name, s in samples.items()}

    @staticmethod
    def loss(output: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
        return nn.functional.mse_loss(output, target)

    @staticmethod
    def constant_output(split: Split) -> torch.Tensor:
        """The training mean crossing (normalised target 0)."""
        return torch.zeros_like(split.targets)

    def metadata(self) -> dict:
        return {"target_mean": self.target_mean.tolist(), "target_std": self.target_std.tolist(),
                "min_points": self.min_points, "augmented_train_tracks": self.train_tracks,
                "window": self.window, **self.input_normalisation, "datasets": self.datasets,
                "object": ", ".join(sorted({d["object"] for d in self.datasets})),
                "camera_noise_from": self.camera_noise_from or ""}

    def fitted_metadata(self, model, metadata) -> dict:
        return {}

    def test_metrics(self, model, metadata) -> dict:
        return predictor_metrics(model, metadata, self.test_points, self.test_samples,
                                 self.target_mean)


def localizer_covariance_P(weights: Path) -> np.ndarray:
    """A localiser's validation residual covariance, in the paper frame (default camera)."""
    _, metadata = load_weights(weights, "localizer")
    if "residual_covariance_C" not in metadata:
        raise DatasetError(f"{weights}: records no residual covariance to augment with")
    camera = DepthCameraConfig()
    R = camera_mount(camera).rotation().matrix()
    return R @ np.asarray(metadata["residual_covariance_C"]) @ R.T


def _data_fingerprint(data: list[Path]) -> str:
    """One hash of the datasets' manifests; one folder's is unchanged (old checkpoints resume)."""
    texts = []
    for folder in data:
        manifest = read_manifest(folder)
        texts.append(json.dumps({k: manifest[k] for k in ("kind", "config", "splits", "shards")},
                                sort_keys=True))
    return hashlib.sha256("\n".join(texts).encode()).hexdigest()


@torch.no_grad()
def _evaluate(model, loss, split: Split, batch: int) -> float:
    model.eval()
    total = 0.0
    for start in range(0, len(split.inputs), batch):
        out = model(split.inputs[start:start + batch])
        total += float(loss(out, split.targets[start:start + batch])) * len(out)
    return total / max(len(split.inputs), 1)


def _save_atomically(payload, path: Path) -> None:
    temporary = path.with_name(f".{path.name}.partial")
    torch.save(payload, temporary)
    os.replace(temporary, path)


def train_network(network: str, data: Path | list[Path], out: Path,
                  options: TrainingOptions) -> dict:
    """Trains (or resumes), writes weights, curve and metrics; returns the report.

    `data` is one dataset folder, or for the predictor several trajectory datasets whose
    splits are trained on together (tracks of different localisers, for example).
    """
    data = [Path(data)] if isinstance(data, (str, Path)) else [Path(d) for d in data]
    if len(set(data)) != len(data):
        raise DatasetError(f"{', '.join(map(str, data))}: a dataset folder is given twice")
    if network != "predictor" and len(data) != 1:
        raise DatasetError(f"{', '.join(map(str, data))}: the {network} trains on one dataset "
                           f"folder, got {len(data)}")
    started = time.monotonic()
    torch.set_num_threads(options.threads or os.cpu_count() or 1)
    torch.manual_seed(options.seed)
    if network == "localizer":
        if options.label_check_m is not None and not options.label_check_m > 0:
            raise DatasetError(f"label_check_m = {options.label_check_m}: expected a distance "
                               "> 0 m")
        task = LocalizerTask(data[0], options.augment, options.label_check_m)
    elif network == "segmenter":
        task = SegmenterTask(data[0])
    else:
        task = PredictorTask(data, options.seed, options.camera_noise_from, options.window,
                             options.normalise_inputs)
    crops = np.random.default_rng([options.seed, 0xC0])
    batch = options.batch_size or task.default_batch
    model = build_network(network, task.input_shape)
    optimiser = torch.optim.Adam(model.parameters(), lr=options.learning_rate)
    out = Path(out)
    checkpoint_path = out.with_name(out.name + ".checkpoint.pt")
    identity = {"network": network, "data": _data_fingerprint(data), "batch_size": batch,
                "learning_rate": options.learning_rate, "seed": options.seed,
                "camera_noise_from": str(options.camera_noise_from or ""),
                "init_from": str(options.init_from or ""), "window": options.window,
                "normalise_inputs": options.normalise_inputs, "augment": options.augment,
                "label_check_m": options.label_check_m}
    if options.init_from is not None:
        initial, _ = load_weights(options.init_from, network, task.input_shape)
        model.load_state_dict(initial.state_dict())
    history = {"epoch": [], "train_loss": [], "validation_loss": []}
    best = {"loss": math.inf, "epoch": 0, "state": None}
    epoch, compute_s = 0, 0.0
    if checkpoint_path.is_file():
        saved = torch.load(checkpoint_path, map_location="cpu", weights_only=True)
        if saved.get("identity") == identity:
            model.load_state_dict(saved["model"])
            optimiser.load_state_dict(saved["optimiser"])
            history, best = saved["history"], saved["best"]
            epoch, compute_s = saved["epoch"], saved["compute_s"]
            torch.set_rng_state(saved["rng"])
            if "crop_rng" in saved:
                crops.bit_generator.state = json.loads(saved["crop_rng"])
    stop_reason = "epochs"
    bar = tqdm(total=options.epochs, initial=min(epoch, options.epochs), unit="epoch",
               disable=not options.show_progress, desc=f"train {network}")
    train = task.splits["train"]
    first_epoch = epoch
    while epoch < options.epochs:
        if options.patience and epoch - best["epoch"] >= options.patience:
            stop_reason = "patience"
            break
        # Every run trains at least one epoch, so that repeated short runs make progress.
        if (options.time_limit_min and epoch > first_epoch
                and time.monotonic() - started > 60 * options.time_limit_min):
            stop_reason = "time limit"
            break
        epoch_start = time.monotonic()
        model.train()
        order = torch.randperm(len(train.inputs))
        total = 0.0
        for start in range(0, len(order), batch):
            index = order[start:start + batch]
            optimiser.zero_grad()
            inputs, targets = task.training_batch(train, index, crops)
            loss = task.loss(model(inputs), targets)
            loss.backward()
            optimiser.step()
            total += loss.item() * len(index)
        epoch += 1
        validation = _evaluate(model, task.loss, task.splits["validation"], task.eval_batch)
        history["epoch"].append(epoch)
        history["train_loss"].append(total / len(order))
        history["validation_loss"].append(validation)
        if validation < best["loss"]:
            best = {"loss": validation, "epoch": epoch,
                    "state": {k: v.detach().clone() for k, v in model.state_dict().items()}}
        compute_s += time.monotonic() - epoch_start
        _save_atomically({"identity": identity, "model": model.state_dict(),
                          "optimiser": optimiser.state_dict(), "history": history,
                          "best": best, "epoch": epoch, "compute_s": compute_s,
                          "rng": torch.get_rng_state(),
                          "crop_rng": json.dumps(crops.bit_generator.state)}, checkpoint_path)
        bar.update(1)
        bar.set_postfix(train=f"{history['train_loss'][-1]:.4f}", val=f"{validation:.4f}")
    bar.close()
    if best["state"] is None:
        raise ValueError(f"{checkpoint_path}: no epoch trained (epochs {options.epochs})")
    model.load_state_dict(best["state"])
    model.eval()
    baseline = _evaluate_constant(task)
    task_metadata = task.metadata()
    summary = {
        "network": network, "object": task_metadata.get("object", "piglet"),
        "data": ", ".join(map(str, data)), "epochs_trained": epoch,
        "epochs_asked": options.epochs, "stopped_by": stop_reason, "best_epoch": best["epoch"],
        "best_validation_loss": best["loss"],
        "validation_loss_of_training_mean": baseline,
        "training_compute_s": compute_s,
        **{k: v for k, v in asdict(options).items()
           if k not in ("show_progress", "camera_noise_from", "init_from")},
        "camera_noise_from": str(options.camera_noise_from or ""),
        "init_from": str(options.init_from or ""),
        "batch_size": batch, "threads": torch.get_num_threads(),
        "train_samples": int(len(train.inputs)),
        "augmented_train_tracks": getattr(task, "train_tracks", None),
        "datasets": getattr(task, "datasets", None),
        "dropped_by_label_check": getattr(task, "dropped_by_check", None) or None,
        "validation_samples": int(len(task.splits["validation"].inputs)),
    }
    metadata = {**task_metadata, "training": summary}
    metadata.update(task.fitted_metadata(model, metadata))
    save_weights(out, network, model, task.input_shape, metadata)
    metrics = task.test_metrics(model, metadata)
    report = {"summary": summary, "test": metrics, "history": history}
    _write_json(out.with_suffix(".json"), report)
    _plot_curve(out.with_suffix(".png"), history, baseline, network)
    return report


def _evaluate_constant(task) -> float:
    """Validation loss of always answering the training mean."""
    split = task.splits["validation"]
    return float(task.loss(task.constant_output(split), split.targets))


def _write_json(path: Path, report: dict) -> None:
    temporary = path.with_name(f".{path.name}.partial")
    temporary.write_text(json.dumps(report, indent=1) + "\n")
    os.replace(temporary, path)


def _plot_curve(path: Path, history: dict, baseline: float, network: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(figsize=(6, 4))
    axes.semilogy(history["epoch"], history["train_loss"], label="training")
    axes.semilogy(history["epoch"], history["validation_loss"], label="validation")
    axes.axhline(baseline, color="grey", linestyle="--", label="validation, training mean")
    axes.set_xlabel("epoch")
    axes.set_ylabel("loss (normalised)")
    axes.set_title(f"CNN {network}")
    axes.legend()
    figure.tight_layout()
    temporary = path.with_name(f".{path.stem}.partial.png")
    figure.savefig(temporary, dpi=100)
    plt.close(figure)
    os.replace(temporary, path)
