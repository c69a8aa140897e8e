"""The paper's two networks (Catal et al., section IV.B), in torch.

LocalizerNet: VGG16-style, four (3x3 convolution + PReLU + 2x2 max-pool) blocks and two
dense layers (PReLU after the first) on RGB-D; out (x, y, z) in the camera frame
(normalised by the training set's statistics) plus a presence logit, so that a frame
without Piglet gives "no detection" rather than a made-up position.

SegmenterNet (ours, beside the paper's): a small encoder-decoder (U-Net style) on the same
RGB-D input; out one logit per pixel, whether it shows Piglet. The localiser that uses it
reads Piglet's depth from the camera's depth image instead of regressing it.

PredictorNet: one 1D convolution over the ten time steps, three dense layers, PReLU
after each hidden layer; in the (10, 5) window, out the crossing's (X, Y) [m].
"""

from __future__ import annotations

import torch
from torch import nn

LOCALIZER_CHANNELS = (16, 32, 64, 64)
LOCALIZER_HIDDEN = 128
SEGMENTER_CHANNELS = (8, 16, 32)
SEGMENTER_DECODER = (16, 8, 8)
PREDICTOR_FILTERS = 32
PREDICTOR_HIDDEN = (64, 32)


class LocalizerNet(nn.Module):
    """(B, 4, H, W) RGB-D in [0, 1] -> (B, 4): normalised camera-frame (x, y, z), presence."""

    def __init__(self, height: int, width: int, channels=LOCALIZER_CHANNELS,
                 hidden: int = LOCALIZER_HIDDEN):
        super().__init__()
        layers, previous = [], 4
        for out in channels:
            layers += [nn.Conv2d(previous, out, 3, padding=1), nn.PReLU(out), nn.MaxPool2d(2)]
            previous = out
        self.features = nn.Sequential(*layers)
        h, w = height, width
        for _ in channels:
            h, w = h // 2, w // 2
        if h < 1 or w < 1:
            raise ValueError(f"input {height}x{width} is too small for {len(channels)} poolings")
        self.head = nn.Sequential(nn.Flatten(), nn.Linear(previous * h * w, hidden),
                                  nn.PReLU(hidden), nn.Linear(hidden, 4))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.head(self.features(x))


def _conv(inputs: int, outputs: int) -> nn.Sequential:
    return nn.Sequential(nn.Conv2d(inputs, outputs, 3, padding=1), nn.PReLU(outputs))


class SegmenterNet(nn.Module):
    """(B, 4, H, W) RGB-D in [0, 1] -> (B, 1, H, W): per-pixel logit of "Piglet".

    Three encoder levels (3x3 convolution, PReLU, 2x2 max-pool), a bottleneck at 1/8
    resolution, and a narrower decoder that upsamples and joins each level's features
    (skip connections), so that the answer keeps full input resolution; about 65 M
    multiply-adds at 120x160, a few milliseconds on one core. Being fully convolutional
    it trains on crops and runs on whole frames. H and W must be multiples of 8.
    """

    def __init__(self, height: int, width: int, channels=SEGMENTER_CHANNELS,
                 decoder=SEGMENTER_DECODER):
        super().__init__()
        levels = len(channels)
        if height % 2**levels or width % 2**levels:
            raise ValueError(f"input {height}x{width} is not a multiple of {2**levels}")
        self.encoder = nn.ModuleList()
        previous = 4
        for out in channels:
            self.encoder.append(_conv(previous, out))
            previous = out
        self.pool = nn.MaxPool2d(2)
        self.bottleneck = _conv(previous, previous)
        self.decoder = nn.ModuleList()
        for skip, out in zip(reversed(channels), decoder):
            self.decoder.append(_conv(previous + skip, out))
            previous = out
        self.head = nn.Conv2d(previous, 1, 1)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        skips = []
        for block in self.encoder:
            x = block(x)
            skips.append(x)
            x = self.pool(x)
        x = self.bottleneck(x)
        for block, skip in zip(self.decoder, reversed(skips)):
            x = nn.functional.interpolate(x, scale_factor=2, mode="nearest")
            x = block(torch.cat([x, skip], dim=1))
        return self.head(x)


class PredictorNet(nn.Module):
    """(B, 10, 5) window -> (B, 2): the interception point's (X, Y) [m]."""

    def __init__(self, window: int = 10, features: int = 5, filters: int = PREDICTOR_FILTERS,
                 hidden=PREDICTOR_HIDDEN):
        super().__init__()
        self.conv = nn.Sequential(nn.Conv1d(features, filters, 3), nn.PReLU(filters))
        sizes = [filters * (window - 2), *hidden]
        dense = []
        for a, b in zip(sizes, sizes[1:]):
            dense += [nn.Linear(a, b), nn.PReLU(b)]
        self.dense = nn.Sequential(nn.Flatten(), *dense, nn.Linear(sizes[-1], 2))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.dense(self.conv(x.transpose(1, 2)))
