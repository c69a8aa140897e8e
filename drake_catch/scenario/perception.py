"""The perception section (`perception`): which localiser, its networks, the track."""

# No `from __future__ import annotations`: yaml_load_typed reads the field types.
from dataclasses import dataclass, field

from drake_catch.scenario.errors import require, require_choice


@dataclass
class PerceptionConfig:
    """Localisers and the track."""

    # colour (the paper's HSV filter), cnn (the paper's learned localiser), cnn_mask
    # (ours: a CNN marks Piglet's pixels, depth from the depth image) or none;
    # auto: colour for track predictors.
    localizer: str = "auto"
    radar: bool = True
    # A second camera beside the interception plane (scenario.side_camera), located by
    # the colour filter; off as in the paper.
    side_camera: bool = False
    # OpenCV HSV range of Piglet's pink (H in 0-180): hue 331 deg -> H 165.
    hsv_lower: list[int] = field(default_factory=lambda: [155, 80, 50])
    hsv_upper: list[int] = field(default_factory=lambda: [179, 255, 255])
    # The track starts anew after a gap this long without detections [s].
    new_track_gap_s: float = 0.5
    track_rate_hz: float = 200.0
    # The CNN localiser: its weights file (empty: the shipped models/cnn_localizer.pt),
    # the input it expects (frames are resized to it), its presence threshold, and
    # torch CPU threads for its inference.
    cnn_weights: str = ""
    cnn_input_height: int = 120
    cnn_input_width: int = 160
    cnn_presence_threshold: float = 0.5
    cnn_threads: int = 1
    # The segmenting localiser (cnn_mask, ours): its weights (empty: the shipped
    # models/cnn_mask_localizer.pt; same input as cnn) and its per-pixel threshold.
    cnn_mask_weights: str = ""
    cnn_mask_threshold: float = 0.5

    def validate(self, where: str, key: str = "perception",
                 localizers: tuple[str, ...] = ()) -> None:
        """A registered localiser (`localizers`), a usable network input, an HSV range."""
        require_choice(self.localizer, localizers, where, f"{key}.localizer")
        require(8 <= self.cnn_input_height <= 4096 and 8 <= self.cnn_input_width <= 4096,
                where, f"{key}.cnn_input_height/width", "8 to 4096 pixels",
                [self.cnn_input_height, self.cnn_input_width])
        for name in ("cnn_presence_threshold", "cnn_mask_threshold"):
            value = getattr(self, name)
            require(0.0 < value < 1.0, where, f"{key}.{name}", "a probability in (0, 1)",
                    value)
        require(1 <= self.cnn_threads <= 256, where, f"{key}.cnn_threads", "1 to 256 threads",
                self.cnn_threads)
        require(len(self.hsv_lower) == 3 and len(self.hsv_upper) == 3, where,
                f"{key}.hsv_lower/hsv_upper", "three integers each (H 0-179, S, V 0-255)",
                [self.hsv_lower, self.hsv_upper])
