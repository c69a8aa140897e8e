"""The camera localisers by name: what `perception.localizer` builds, and what it needs.

A new localiser is a `FrameLocalizer` (frame in, detection out) added here under its
name (and to `scenario.CAMERA_LOCALIZERS`); the cell, the CLI and `evaluate-localizers`
take it from this table, and nothing else in the diagram changes.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from pydrake.math import RigidTransform

from drake_catch.perception.cnn_localizer import CnnLocalizer
from drake_catch.perception.cnn_mask_localizer import CnnMaskLocalizer
from drake_catch.perception.colour_filter import ColourFilterLocalizer
from drake_catch.perception.frame_localizer import FrameLocalizer
from drake_catch.scenario import DepthCameraConfig, PerceptionConfig


@dataclass(frozen=True)
class CameraLocalizerKind:
    """How to build one localiser, and whether the camera must render every frame for it.

    The colour filter learns nothing from a frame without Piglet in view, so the camera
    may skip rendering those; a learned localiser must see them to tell that Piglet is
    absent.
    """

    system_name: str
    build: Callable[[PerceptionConfig, DepthCameraConfig, RigidTransform], FrameLocalizer]
    sees_every_frame: bool


CAMERA_LOCALIZER_KINDS: dict[str, CameraLocalizerKind] = {
    "colour": CameraLocalizerKind("colour_filter", ColourFilterLocalizer, False),
    "cnn": CameraLocalizerKind("cnn_localizer", CnnLocalizer, True),
    "cnn_mask": CameraLocalizerKind("cnn_mask_localizer", CnnMaskLocalizer, True),
}


def make_camera_localizer(name: str, perception: PerceptionConfig, camera: DepthCameraConfig,
                          X_PC_believed: RigidTransform) -> FrameLocalizer:
    """The localiser `name` for this camera, seeing through the believed camera pose."""
    return CAMERA_LOCALIZER_KINDS[name].build(perception, camera, X_PC_believed)
