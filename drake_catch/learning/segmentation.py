"""Training task and test metrics of the segmenting localiser's network (SegmenterNet).

Targets: the share of each network pixel that Piglet covers in the ideal label image
(the dataset's `mask`). Loss: per-pixel binary cross-entropy plus a soft Dice term over
the batch, since Piglet covers 0.01-1 % of a frame and cross-entropy alone is content
to answer "no Piglet" everywhere. The network is fully convolutional, so it trains on
random 64x64 crops (most of them around Piglet, the rest anywhere), flipped left-right
and under a random gain per colour channel (lamp colour and strength), and is validated
and tested on whole frames.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
from torch import nn

from drake_catch.learning import localization_data
from drake_catch.learning.errors import DatasetError
from drake_catch.learning.shards import load_splits, read_manifest
from drake_catch.networks.preprocess import network_input

CROP_PX = 64
CROP_ON_PIGLET = 0.7
COLOUR_GAIN = 0.15
PRESENCE_THRESHOLD = 0.5


class SegmenterSplit:
    """Whole frames of one split: network inputs and mask targets (N, 1, H, W)."""

    def __init__(self, arrays: dict[str, np.ndarray]):
        self.inputs = torch.from_numpy(network_input(arrays["colour"], arrays["depth_mm"]))
        self.targets = torch.from_numpy(arrays["mask"].astype(np.float32)[:, None] / 255.0)


class SegmenterTask:
    network = "segmenter"
    default_batch = 32
    eval_batch = 32

    def __init__(self, data: Path):
        manifest = read_manifest(data)
        self.config = manifest["config"]
        arrays = load_splits(data, localization_data.KIND)
        if "mask" not in arrays["train"]:
            raise DatasetError(f"{data}: its frames carry no Piglet mask (made before "
                               "drake-catch 0.10); generate the dataset again")
        height, width = int(self.config["height"]), int(self.config["width"])
        if height % 8 or width % 8 or height < CROP_PX or width < CROP_PX:
            raise DatasetError(f"{data}: frames are {height}x{width}; the segmenter needs "
                               f"multiples of 8 of at least {CROP_PX}")
        self.input_shape = [4, height, width]
        self.splits = {name: SegmenterSplit(a) for name, a in arrays.items()}
        if not (self.splits["train"].targets > 0.5).any():
            raise DatasetError(f"{data}: no training frame shows Piglet")
        self.test_arrays = arrays["test"]
        self._centres = _mask_centres(arrays["train"]["mask"])

    def training_batch(self, split: SegmenterSplit, index: torch.Tensor,
                       generator: np.random.Generator) -> tuple[torch.Tensor, torch.Tensor]:
        """Random crops of the frames `index`, flipped and re-lit at random."""
        height, width = split.inputs.shape[-2:]
        inputs, targets = [], []
        for i in index.tolist():
            centre = self._centres[i]
            if centre is not None and generator.uniform() < CROP_ON_PIGLET:
                row = int(centre[0] + generator.integers(-CROP_PX // 3, CROP_PX // 3 + 1))
                col = int(centre[1] + generator.integers(-CROP_PX // 3, CROP_PX // 3 + 1))
            else:
                row, col = int(generator.integers(height)), int(generator.integers(width))
            r0 = int(np.clip(row - CROP_PX // 2, 0, height - CROP_PX))
            c0 = int(np.clip(col - CROP_PX // 2, 0, width - CROP_PX))
            x = split.inputs[i, :, r0:r0 + CROP_PX, c0:c0 + CROP_PX].clone()
            y = split.targets[i, :, r0:r0 + CROP_PX, c0:c0 + CROP_PX]
            gain = torch.from_numpy(generator.uniform(1 - COLOUR_GAIN, 1 + COLOUR_GAIN, 3)
                                    .astype(np.float32))
            x[:3] = (x[:3] * gain[:, None, None]).clamp(0.0, 1.0)
            if generator.uniform() < 0.5:
                x, y = x.flip(-1), y.flip(-1)
            inputs.append(x)
            targets.append(y)
        return torch.stack(inputs), torch.stack(targets)

    @staticmethod
    def loss(output: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
        cross_entropy = nn.functional.binary_cross_entropy_with_logits(output, target)
        probability = torch.sigmoid(output)
        dice = 1.0 - (2.0 * (probability * target).sum() + 1.0) / (
            probability.sum() + target.sum() + 1.0)
        return cross_entropy + dice

    def constant_output(self, split: SegmenterSplit) -> torch.Tensor:
        """Every pixel at the training frames' mean Piglet share."""
        rate = float(self.splits["train"].targets.mean().clamp(1e-6, 1 - 1e-6))
        return torch.full_like(split.targets, float(np.log(rate / (1 - rate))))

    def metadata(self) -> dict:
        camera = self.config["camera"]
        thrown = self.config.get("object", "piglet")
        return {"output": f"{thrown}_logit_per_pixel", "labels": "truth_mask",
                "presence_threshold": PRESENCE_THRESHOLD, "object": thrown,
                "camera": {k: camera[k] for k in ("width", "height", "focal_px", "cx_px",
                                                  "cy_px")}}

    def fitted_metadata(self, model, metadata) -> dict:
        return {}

    def test_metrics(self, model, metadata) -> dict:
        return segmenter_metrics(model, self.test_arrays, self.eval_batch)


def _mask_centres(masks: np.ndarray) -> list[tuple[float, float] | None]:
    """Each frame's Piglet centroid (row, col) at network resolution, None without one."""
    centres = []
    for mask in masks:
        rows, cols = np.nonzero(mask > 127)
        centres.append((rows.mean(), cols.mean()) if len(rows) else None)
    return centres


@torch.no_grad()
def segmenter_probabilities(model: torch.nn.Module, colour: np.ndarray, depth_mm: np.ndarray,
                            batch: int = 32) -> np.ndarray:
    """(N, H, W) per-pixel probability of Piglet for stored frames."""
    out = []
    for start in range(0, len(colour), batch):
        x = torch.from_numpy(network_input(colour[start:start + batch],
                                           depth_mm[start:start + batch]))
        out.append(torch.sigmoid(model(x))[:, 0].numpy())
    return np.concatenate(out)


def segmenter_metrics(model, test: dict[str, np.ndarray], batch: int = 32) -> dict:
    """Presence, overlap and the pixel error of Piglet's centroid on the test frames.

    Truth: Piglet in view (the dataset's `truth_present`) and its mask. The centroid
    error is in network pixels, between the centroids of the predicted and the true
    mask, on frames where both exist.
    """
    probability = segmenter_probabilities(model, test["colour"], test["depth_mm"], batch)
    says_present = probability.reshape(len(probability), -1).max(axis=1) >= PRESENCE_THRESHOLD
    truth_present = test["truth_present"].astype(bool)
    predicted = probability >= PRESENCE_THRESHOLD
    true_mask = test["mask"] > 127
    intersection = (predicted & true_mask).sum(axis=(1, 2))
    union = (predicted | true_mask).sum(axis=(1, 2))
    both = truth_present & says_present & true_mask.any(axis=(1, 2))
    errors = []
    for i in np.nonzero(both)[0]:
        p = np.argwhere(predicted[i]).mean(axis=0)
        t = np.argwhere(true_mask[i]).mean(axis=0)
        errors.append(float(np.linalg.norm(p - t)))
    return {
        "frames": int(len(truth_present)), "frames_with_piglet": int(truth_present.sum()),
        "presence_accuracy": float(np.mean(says_present == truth_present)),
        "detection_rate": float(says_present[truth_present].mean())
        if truth_present.any() else None,
        "false_detection_rate": float(says_present[~truth_present].mean())
        if (~truth_present).any() else None,
        "mean_iou_with_piglet": float(np.mean(intersection[both] / np.maximum(union[both], 1)))
        if both.any() else None,
        "median_centroid_error_px": float(np.median(errors)) if errors else None,
        "p95_centroid_error_px": float(np.percentile(errors, 95)) if errors else None,
    }
