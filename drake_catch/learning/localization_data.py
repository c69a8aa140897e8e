"""The localiser's dataset: rendered RGB-D frames of thrown Piglets with 3D labels.

Piglet unless the scenario's `throw.object` names another object: then its model, mass
(its drag flight) and colour-filter range (the labels, and the hues panels avoid); the
manifest records the object.

Each sample is its own seeded throw (distance, aim, spin from the scenario's thrower),
seen at a random time of its drag flight, in the plain cell the closed loop renders or
in one of the dataset's random environments (lights, backdrops). About
`present_fraction` of the frames show Piglet; the rest are times when it is outside
the view (just after release, or above the camera at the end). The frame goes through
the scenario's camera model (depth noise, invalid depth, colour noise and motion blur
as configured; capture latency does not apply to a single frame), then is stored at
the network's resolution.

Each frame also stores Piglet's pixels at the network's resolution (`mask`, the
covered share of each pixel, 0-255, from the ideal label image at capture time), the
target of the segmenting localiser. Labels, in the paper frame: ground truth (Piglet's
centre; present when at least `min_visible_px` of it are in view) or, as the paper
did, the colour filter's output on the full-resolution frame through the believed
camera pose (`labels = "colour"`). Both are stored, with the colour filter's answer,
so a test can compare the two on the same frames.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import NamedTuple

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

from drake_catch.contracts import CameraFrame, Detection
from drake_catch.frames import INTERCEPTION_PLANE_Z_M
from drake_catch.learning.render_rig import (
    Environment,
    FrameRig,
    RenderedFrame,
    sample_environment,
)
from drake_catch.learning.shards import ShardPlan, sample_seed
from drake_catch.networks.preprocess import resize_frame, resize_mask
from drake_catch.perception.colour_filter import ColourFilterLocalizer
from drake_catch.scenario import Scenario
from drake_catch.world.aerodynamics import nominal_drag_per_m, propagate, propagate_to_plane
from drake_catch.world.mounting import believed_pose, camera_mount
from drake_catch.world.thrower import sample_throw
from drake_catch.world.thrower_figure import ReleaseState

KIND = "localization"
LABEL_SOURCES = ("truth", "colour")


@dataclass
class LocalizationDataConfig:
    """What the dataset holds; the manifest records it, and a resume must match it."""

    seed: int = 1
    labels: str = "truth"
    # The paper's split (docs/sources.md).
    train: int = 5437
    validation: int = 376
    test: int = 483
    height: int = 120
    width: int = 160
    # Random lab conditions, plus the closed loop's own scene (the plain cell under the
    # renderer's default light) for this share of the frames.
    environments: int = 64
    plain_cell_fraction: float = 0.25
    present_fraction: float = 0.8
    min_visible_px: int = 40
    distance_range_m: list[float] = field(default_factory=lambda: [4.0, 7.0])
    shard_size: int = 128

    def split_sizes(self) -> dict[str, int]:
        return {"train": self.train, "validation": self.validation, "test": self.test}


def _quaternion_rotation(wxyz: np.ndarray) -> RotationMatrix:
    from pydrake.common.eigen_geometry import Quaternion
    return RotationMatrix(Quaternion(np.asarray(wxyz, dtype=float)))


def _axis_angle_rotation(rotation_vector: np.ndarray) -> RotationMatrix:
    from pydrake.common.eigen_geometry import AngleAxis
    angle = float(np.linalg.norm(rotation_vector))
    if angle < 1e-12:
        return RotationMatrix()
    return RotationMatrix(AngleAxis(angle, np.asarray(rotation_vector) / angle))


class DrawnSample(NamedTuple):
    """One rendered sample and what it was drawn from."""

    frame: RenderedFrame
    time_s: float
    distance_m: float
    velocity_P: np.ndarray  # Piglet's velocity, paper frame [m/s]
    environment: int  # 0: the plain cell
    seed: int


class LocalizationSampler:
    """Renders the samples of one dataset; build once per process, then call per shard."""

    def __init__(self, scenario: Scenario, config: LocalizationDataConfig):
        self.scenario = scenario
        self.config = config
        rng = np.random.default_rng([config.seed, 0xE4])
        # Index 0: the plain cell, as the closed loop renders it; then random conditions.
        hsv = (tuple(scenario.perception.hsv_lower), tuple(scenario.perception.hsv_upper))
        self._environments = [Environment((), ())] + [
            sample_environment(rng, *hsv) for _ in range(config.environments)]
        self._rigs: dict[int, FrameRig] = {}
        self.X_PC_true = camera_mount(scenario.camera)
        self.X_PC_believed = believed_pose(self.X_PC_true, scenario.camera.calibration_error)
        self._colour_filter = ColourFilterLocalizer(scenario.perception, scenario.camera,
                                                    self.X_PC_believed)
        # A point mass's drag flight: exact for a round object, the attitude-averaged
        # drag for the bottle (its frames need plausible poses, not its true flight).
        self._k = nominal_drag_per_m(scenario)

    def rig(self, environment: int) -> FrameRig:
        """The rig of one environment, built when first needed."""
        if environment not in self._rigs:
            self._rigs[environment] = FrameRig(self.scenario, self._environments[environment])
        return self._rigs[environment]

    def label_pose(self) -> RigidTransform:
        return label_pose(self.scenario, self.config)

    def _in_view(self, p_P: np.ndarray) -> bool:
        c = self.scenario.camera
        x, y, z = self.X_PC_true.inverse() @ p_P
        if z < c.min_depth_m:
            return False
        u, v = c.focal_px * x / z + c.cx_px, c.focal_px * y / z + c.cy_px
        return 5 <= u < c.width - 5 and 5 <= v < c.height - 5

    def draw(self, index: int) -> DrawnSample:
        """Sample `index`, rendered at the camera's full resolution."""
        c = self.config
        seed = sample_seed(c.seed, index)
        rng = np.random.default_rng(seed)
        distance = float(rng.uniform(*c.distance_range_m))
        throw = sample_throw(self.scenario.throw, distance, np.asarray(
            self.scenario.robot.home_xy_m), self._k, seed)
        crossing = propagate_to_plane(throw.position_m, throw.velocity_m_s, self._k,
                                      INTERCEPTION_PLANE_Z_M)
        end_s = (crossing.time_to_cross_s if crossing else throw.intended_flight_time_s) + 0.05
        want_visible = rng.uniform() < c.present_fraction
        for _ in range(40):
            t = float(rng.uniform(0.0, end_s))
            p, v = propagate(throw.position_m, throw.velocity_m_s, self._k, t)
            if self._in_view(p) == want_visible:
                break
        R = _axis_angle_rotation(throw.angular_velocity_rad_s * t) @ _quaternion_rotation(
            throw.orientation_wxyz)
        plain = c.environments == 0 or rng.uniform() < c.plain_cell_fraction
        environment = 0 if plain else 1 + int(rng.integers(c.environments))
        frame = self.rig(environment).render(t, ReleaseState(tuple(throw.position_m),
                                                             tuple(throw.velocity_m_s)),
                                p, v, R, throw.angular_velocity_rad_s, seed)
        return DrawnSample(frame, t, distance, v, environment, seed)

    def sample(self, index: int) -> dict[str, np.ndarray]:
        c = self.config
        frame, t, distance, _, environment, seed = self.draw(index)
        detection = self._colour_filter.locate(CameraFrame(t, 0, frame.colour, frame.depth_m))
        colour_found = isinstance(detection, Detection)
        colour_P = np.array(detection.position_m if colour_found else [np.nan] * 3)
        truth_present = frame.visible_px >= c.min_visible_px
        if c.labels == "truth":
            label_present, label_P = truth_present, frame.p_P
        else:
            label_present, label_P = colour_found, colour_P
        label_C = (self.label_pose().inverse() @ label_P if label_present
                   else np.full(3, np.nan))
        colour_small, depth_mm = resize_frame(frame.colour, frame.depth_m, c.height, c.width)
        return {
            "colour": colour_small, "depth_mm": depth_mm,
            "mask": resize_mask(frame.mask, c.height, c.width),
            "label_present": np.bool_(label_present), "label_C": label_C.astype(np.float32),
            "label_P": (label_P if label_present else np.full(3, np.nan)).astype(np.float32),
            "truth_P": frame.p_P.astype(np.float32), "visible_px": np.int32(frame.visible_px),
            "truth_present": np.bool_(truth_present),
            "colour_filter_P": colour_P.astype(np.float32),
            "environment": np.int8(environment), "time_s": np.float32(t),
            "distance_m": np.float32(distance), "sample_seed": np.uint32(seed),
        }

    def make_shard(self, plan: ShardPlan) -> dict[str, np.ndarray]:
        rows = [self.sample(plan.first_index + i) for i in range(plan.count)]
        return {key: np.stack([row[key] for row in rows]) for key in rows[0]}



def label_pose(scenario: Scenario, config: LocalizationDataConfig) -> RigidTransform:
    """The camera pose through which labels are made: true for truth, believed for colour."""
    X_PC = camera_mount(scenario.camera)
    if config.labels == "truth":
        return X_PC
    return believed_pose(X_PC, scenario.camera.calibration_error)


def manifest_config(scenario: Scenario, config: LocalizationDataConfig) -> dict:
    """The config as the manifest records it, with the camera and its poses."""
    X_PC = camera_mount(scenario.camera)
    believed = believed_pose(X_PC, scenario.camera.calibration_error)
    return {**asdict(config), "object": scenario.throw.object, "camera": asdict(scenario.camera),
            "X_PC_label": label_pose(scenario, config).GetAsMatrix4().tolist(),
            "X_PC_believed": believed.GetAsMatrix4().tolist(),
            "X_PC_true": X_PC.GetAsMatrix4().tolist()}
