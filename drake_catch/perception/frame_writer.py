"""FrameWriter: what the camera saw, frame by frame, as PNG files (`--frames DIR`).

For every delivered frame it writes, into `<folder>/seed<N>/` for the throw's seed,
`<index>_colour.png`, `<index>_depth.png` (false
colour, black where invalid) and `<index>_mask.png` (the colour filter's mask, with its
detection drawn as a circle where it projects into the image). A user looks at these to
see why a throw was missed. Files are named by frame index, so the writer keeps no state.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
from pydrake.common.value import AbstractValue

from drake_catch.contracts import CameraFrame, Detection, NoFrame
from drake_catch.perception.colour_filter import ColourFilterLocalizer
from drake_catch.scenario import DepthCameraConfig
from drake_catch.seeding import SeededSystem


def false_colour_depth(depth_m: np.ndarray, max_depth_m: float) -> np.ndarray:
    """Depth as a BGR turbo map, near = red; invalid (0) pixels black."""
    scaled = np.clip(255.0 * (1.0 - depth_m / max_depth_m), 0, 255).astype(np.uint8)
    image = cv2.applyColorMap(scaled, cv2.COLORMAP_TURBO)
    image[depth_m <= 0] = 0
    return image


class FrameWriter(SeededSystem):
    """Input `frame`; writes PNGs into the throw's folder at each new frame.

    It draws no random numbers: the per-throw seed parameter names the folder.
    """

    def __init__(self, folder: Path, camera: DepthCameraConfig, localizer: ColourFilterLocalizer):
        super().__init__(salt="frames")
        self._folder = Path(folder)
        self._camera = camera
        self._localizer = localizer
        self._frame = self.DeclareAbstractInputPort("frame", AbstractValue.Make(NoFrame()))
        self.DeclarePeriodicPublishEvent(0.25 / camera.fps, 0.0, self._publish)

    def _publish(self, context) -> None:
        frame = self._frame.Eval(context)
        if not isinstance(frame, CameraFrame):
            return
        folder = self._folder / f"seed{self.seed(context)}"
        stem = folder / f"{frame.index:04d}"
        colour_path = stem.with_name(stem.name + "_colour.png")
        if colour_path.exists():
            return
        folder.mkdir(parents=True, exist_ok=True)
        cv2.imwrite(str(colour_path), cv2.cvtColor(frame.colour, cv2.COLOR_RGB2BGR))
        cv2.imwrite(str(stem.with_name(stem.name + "_depth.png")),
                    false_colour_depth(frame.depth_m, self._camera.max_depth_m))
        detection, result = self._localizer.locate_with_mask(frame)
        mask = np.zeros(frame.depth_m.shape, np.uint8) if result is None else result.mask
        overlay = cv2.cvtColor(mask, cv2.COLOR_GRAY2BGR)
        if isinstance(detection, Detection):
            u, v = self._localizer.project(detection.position_m)
            cv2.circle(overlay, (int(round(u)), int(round(v))), 8, (0, 255, 0), 2)
            cv2.drawMarker(overlay, (int(round(u)), int(round(v))), (0, 255, 0),
                           cv2.MARKER_CROSS, 12, 1)
        cv2.imwrite(str(stem.with_name(stem.name + "_mask.png")), overlay)
