"""From a camera frame to the localiser network's input, the same way in data and in the loop.

Colour is resized with pixel-area averaging (what a lower-resolution sensor would
see); depth with nearest-neighbour, so that invalid pixels (0) stay invalid instead of
being averaged into a depth that no surface has. Depth is stored in millimetres.
"""

from __future__ import annotations

import cv2
import numpy as np

# Depth is scaled by this for the network (the D435's range ends at 10 m).
DEPTH_SCALE_M = 10.0


def resize_frame(colour: np.ndarray, depth_m: np.ndarray, height: int, width: int
                 ) -> tuple[np.ndarray, np.ndarray]:
    """(colour uint8 (h, w, 3), depth uint16 mm (h, w)) at the network's resolution."""
    small = cv2.resize(np.ascontiguousarray(colour), (width, height),
                       interpolation=cv2.INTER_AREA)
    depth = cv2.resize(np.ascontiguousarray(depth_m, dtype=np.float32), (width, height),
                       interpolation=cv2.INTER_NEAREST)
    depth_mm = np.clip(np.round(np.nan_to_num(depth, nan=0.0) * 1000.0), 0, 65535)
    return small, depth_mm.astype(np.uint16)


def network_input(colour: np.ndarray, depth_mm: np.ndarray) -> np.ndarray:
    """float32 (..., 4, h, w): RGB in [0, 1] and depth / 10 m, from resized frames."""
    rgb = np.moveaxis(colour.astype(np.float32) / 255.0, -1, -3)
    depth = (depth_mm.astype(np.float32) / 1000.0 / DEPTH_SCALE_M)[..., None, :, :]
    return np.concatenate([rgb, depth], axis=-3)


def resize_mask(mask: np.ndarray, height: int, width: int) -> np.ndarray:
    """uint8 (height, width): the share of each network pixel that the mask covers, 0-255."""
    share = cv2.resize(np.ascontiguousarray(mask, dtype=np.float32), (width, height),
                       interpolation=cv2.INTER_AREA)
    return np.clip(np.round(share * 255.0), 0, 255).astype(np.uint8)
