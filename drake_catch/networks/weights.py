"""Weights files: a network's parameters plus what it needs to be used correctly.

A file is a dict saved by torch.save: format tag, network name, input shape, target
normalisation, the camera it was trained for (localiser), the training summary, and
the state dict. It is loaded with torch.load(weights_only=True), so a file can hold
tensors and plain values only, never code. Every way a file can be wrong (missing,
truncated, another network, another input shape, a state dict that does not fit)
becomes a WeightsError whose one-line message names the file and what was expected.
"""

from __future__ import annotations

import os
from pathlib import Path

import torch

from drake_catch.assets import MODELS_DIR, resolve_shipped_path
from drake_catch.networks.architectures import LocalizerNet, PredictorNet, SegmenterNet
from drake_catch.networks.errors import WeightsError

FORMAT = "drake-catch-weights"
VERSION = 1
DEFAULT_WEIGHTS = {"localizer": MODELS_DIR / "cnn_localizer.pt",
                   "segmenter": MODELS_DIR / "cnn_mask_localizer.pt",
                   "predictor": MODELS_DIR / "cnn_predictor.pt"}
NETWORKS = tuple(DEFAULT_WEIGHTS)


def weights_path(text: str, network: str) -> Path:
    """A scenario's weights file: empty names the shipped one.

    Otherwise a path from the working directory, `models/<file>.pt` or a package:// URL
    (drake_catch.assets.resolve_shipped_path).
    """
    if not text:
        return DEFAULT_WEIGHTS[network]
    return resolve_shipped_path(text)


def build_network(network: str, input_shape: list[int]) -> torch.nn.Module:
    if network == "localizer":
        return LocalizerNet(int(input_shape[1]), int(input_shape[2]))
    if network == "segmenter":
        return SegmenterNet(int(input_shape[1]), int(input_shape[2]))
    return PredictorNet(int(input_shape[0]), int(input_shape[1]))


def save_weights(path: Path, network: str, model: torch.nn.Module, input_shape: list[int],
                 metadata: dict) -> None:
    """Writes the file atomically (a temporary name, then a rename)."""
    payload = {"format": FORMAT, "version": VERSION, "network": network,
               "input_shape": [int(v) for v in input_shape], **metadata,
               "state_dict": {k: v.detach().clone() for k, v in model.state_dict().items()}}
    path = Path(path)
    temporary = path.with_name(f".{path.name}.partial")
    torch.save(payload, temporary)
    os.replace(temporary, path)


def _shape_text(shape) -> str:
    return "x".join(str(int(v)) for v in shape)


def load_weights(path: Path, network: str, expected_input_shape: list[int] | None = None
                 ) -> tuple[torch.nn.Module, dict]:
    """The network in eval mode and the file's metadata; WeightsError if unusable."""
    path = Path(path)
    expected = (f"a {network} weights file" + (
        f" for input {_shape_text(expected_input_shape)}" if expected_input_shape else ""))
    if not path.is_file():
        raise WeightsError(f"{path}: no such file (expected {expected})")
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as error:  # torch raises many types for truncated or foreign files
        reason = str(error).strip().splitlines()[0] if str(error).strip() else type(error).__name__
        raise WeightsError(f"{path}: not a readable weights file ({reason[:120]}); "
                           f"expected {expected}") from None
    if not isinstance(payload, dict) or payload.get("format") != FORMAT:
        raise WeightsError(f"{path}: not a drake-catch weights file; expected {expected}")
    if payload.get("network") != network:
        raise WeightsError(f"{path}: holds a {payload.get('network')} network; expected {expected}")
    shape = payload.get("input_shape")
    if expected_input_shape is not None and list(shape) != list(expected_input_shape):
        raise WeightsError(f"{path}: trained for input {_shape_text(shape)}; expected input "
                           f"{_shape_text(expected_input_shape)}")
    try:
        model = build_network(network, shape)
        model.load_state_dict(payload["state_dict"])
    except (KeyError, RuntimeError, ValueError, TypeError, IndexError) as error:
        first = str(error).strip().splitlines()[0] if str(error).strip() else repr(error)
        raise WeightsError(f"{path}: parameters do not fit a {network} for input "
                           f"{_shape_text(shape)} ({first[:120]})") from None
    model.eval()
    metadata = {k: v for k, v in payload.items() if k != "state_dict"}
    return model, metadata


CAMERA_KEYS = ("width", "height", "focal_px", "cx_px", "cy_px")


def check_camera(path: Path, metadata: dict, camera) -> None:
    """WeightsError unless the file was trained for this camera's image and intrinsics."""
    trained = metadata.get("camera", {})
    ours = {key: getattr(camera, key) for key in CAMERA_KEYS}
    if any(abs(float(trained.get(k, float("nan"))) - float(v)) > 1e-6 for k, v in ours.items()):
        raise WeightsError(f"{path}: trained for camera {trained}; the scenario's camera "
                           f"is {ours}")
