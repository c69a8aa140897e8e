"""The predictor's dataset: tracks of simulated throws with their true interception points.

Generation simulates each seeded throw in the full cell with both sensors and their
localisers (by default the colour filter; `localizer` picks cnn or cnn_mask so that a
predictor can learn that localiser's errors), the radar filter and the track, the arm
catching with the oracle, and stores the throw's track (capture time, X, Y, Z, sensor
flag; camera 1, radar 0) with the true crossing of the plane Z = -0.4 m (what a perfect
predictor would say: the drag flight's from the release, or for a tumbling bottle the
simulated one's).

Training samples are the track's prefixes that end before the crossing: the last ten
points, each (X, Y, Z, time since the window's first point, sensor flag), zero-padded
at the front when fewer than ten exist; target the crossing's (X, Y). The training
split is augmented with random X/Y shifts of whole tracks, five copies each (the
original and four shifted), as the paper did (379 -> 1895).
"""

from __future__ import annotations

import copy
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from drake_catch.cell import build_cell
from drake_catch.frames import INTERCEPTION_PLANE_Z_M
from drake_catch.learning.shards import ShardPlan, load_splits, read_manifest, sample_seed
from drake_catch.networks.track_features import FEATURES, WINDOW, track_to_array, window_features
from drake_catch.scenario import Scenario
from drake_catch.scenario.objects import OBJECTS
from drake_catch.world.aerodynamics import propagate_to_plane

KIND = "trajectories"
MAX_POINTS = 256  # per stored track; 30 fps camera + 30 fps radar over 1.3 s < 100


@dataclass
class TrajectoryDataConfig:
    """What the dataset holds; the manifest records it, and a resume must match it."""

    seed: int = 1
    # The paper's split (docs/sources.md).
    train: int = 379
    validation: int = 40
    test: int = 40
    distance_range_m: list[float] = field(default_factory=lambda: [4.5, 7.0])
    shard_size: int = 8
    # The camera localiser whose detections make the tracks (drake_catch.registry).
    localizer: str = "colour"

    def split_sizes(self) -> dict[str, int]:
        return {"train": self.train, "validation": self.validation, "test": self.test}


@dataclass(frozen=True)
class PrefixSamples:
    """Every usable prefix of a set of tracks."""

    inputs: np.ndarray  # (N, 10, 5) float32
    targets: np.ndarray  # (N, 2) float32, the crossing's (X, Y)
    track_index: np.ndarray  # (N,) which track
    prefix_length: np.ndarray  # (N,) points in the prefix
    lead_time_s: np.ndarray  # (N,) crossing time minus the prefix's last capture time


def prefix_samples(points: np.ndarray, lengths: np.ndarray, intercepts: np.ndarray,
                   arrivals: np.ndarray, min_points: int, window: int = WINDOW
                   ) -> PrefixSamples:
    """All prefixes with at least `min_points` points whose last point precedes the crossing."""
    inputs, targets, index, length, lead = [], [], [], [], []
    for i, (n, xy, arrival) in enumerate(zip(lengths, intercepts, arrivals)):
        track = points[i, :n]
        for end in range(min_points, n + 1):
            if track[end - 1, 0] >= arrival:
                break
            inputs.append(window_features(track[:end], window))
            targets.append(xy)
            index.append(i)
            length.append(end)
            lead.append(arrival - track[end - 1, 0])
    return PrefixSamples(np.array(inputs, np.float32).reshape(-1, window, FEATURES),
                         np.array(targets, np.float32).reshape(-1, 2),
                         np.array(index, int), np.array(length, int), np.array(lead, float))


def augment_with_shifts(points: np.ndarray, lengths: np.ndarray, intercepts: np.ndarray,
                        arrivals: np.ndarray, copies: int, shift_std_m: tuple[float, float],
                        seed: int) -> tuple[np.ndarray, ...]:
    """The tracks plus (copies - 1) copies shifted in X and Y, points and target alike."""
    rng = np.random.default_rng([seed, 0x5A])
    out_points, out_lengths, out_xy, out_arrival = [points], [lengths], [intercepts], [arrivals]
    for _ in range(copies - 1):
        shift = rng.normal(0.0, shift_std_m, size=(len(points), 2))
        shifted = points.copy()
        valid = np.arange(points.shape[1])[None, :] < lengths[:, None]
        shifted[..., 1:3] += np.where(valid[..., None], shift[:, None, :], 0.0)
        out_points.append(shifted)
        out_lengths.append(lengths)
        out_xy.append(intercepts + shift)
        out_arrival.append(arrivals)
    return (np.concatenate(out_points), np.concatenate(out_lengths), np.concatenate(out_xy),
            np.concatenate(out_arrival))


def add_camera_noise(points: np.ndarray, lengths: np.ndarray, covariance_P: np.ndarray,
                     every: int, seed: int) -> np.ndarray:
    """Camera points of every `every`-th track perturbed with a localiser's error model.

    Half of the covariance as a per-track offset (a localiser's errors persist from frame
    to frame), half as independent per-point noise, so that a predictor trained on the
    colour filter's tracks also learns tracks of a noisier localiser (e.g. the CNN).
    """
    rng = np.random.default_rng([seed, 0xC4])
    half = np.linalg.cholesky(0.5 * np.asarray(covariance_P) + 1e-12 * np.eye(3))
    out = points.copy()
    for i in range(0, len(points), every):
        n = lengths[i]
        camera = out[i, :n, 4] > 0.5
        offset = half @ rng.standard_normal(3)
        noise = rng.standard_normal((int(camera.sum()), 3)) @ half.T
        out[i, :n][camera, 1:4] += offset + noise
    return out


class TrajectorySampler:
    """Simulates the throws of one dataset; build once per process, then call per shard."""

    def __init__(self, scenario: Scenario, config: TrajectoryDataConfig):

        scenario = tracking_scenario(scenario, config.localizer)
        self.scenario = scenario
        self.config = config
        self.cell = build_cell(scenario)

    def sample(self, index: int) -> dict[str, np.ndarray]:
        seed = sample_seed(self.config.seed, index)
        rng = np.random.default_rng([seed, 0xD1])
        distance = float(rng.uniform(*self.config.distance_range_m))
        throw = self.cell.sample_throw(distance, seed)
        outcome = self.cell.simulate(throw).outcome
        track = track_to_array(self.cell.final_track(self.cell.simulator().get_context()))
        intercept_xy_m, arrival_time_s = self._label(throw, outcome)
        stored = np.zeros((MAX_POINTS, 5))
        n = min(len(track), MAX_POINTS)
        stored[:n] = track[:n]
        return {"points": stored, "length": np.int32(n),
                "intercept_xy_m": intercept_xy_m, "arrival_time_s":
                np.float64(arrival_time_s), "release_state": np.concatenate(
                    [throw.position_m, throw.velocity_m_s]), "distance_m": np.float64(distance),
                "throw_seed": np.uint32(seed)}

    def _label(self, throw, outcome) -> tuple[np.ndarray, float]:
        """The throw's true crossing of the plane (X, Y) and when it came [m, s].

        A round object's flight is the point-mass drag flight from its release, integrated
        here to the plane. An elongated one (the bottle) tumbles, its drag changing with
        its attitude, and departs from that flight: its label is the crossing the judge
        saw in the simulation (continued from the last free state when it touched the
        basket first), or the point-mass one if it never crossed.
        """
        if OBJECTS[self.scenario.throw.object].strips and outcome.crossed_plane:
            return np.array(outcome.crossing_xy_m), float(outcome.time_of_flight_s)
        crossing = propagate_to_plane(throw.position_m, throw.velocity_m_s,
                                      self.cell.drag_constant_per_m, INTERCEPTION_PLANE_Z_M)
        return crossing.position_m[:2], float(crossing.time_to_cross_s)

    def make_shard(self, plan: ShardPlan) -> dict[str, np.ndarray]:
        rows = [self.sample(plan.first_index + i) for i in range(plan.count)]
        return {key: np.stack([row[key] for row in rows]) for key in rows[0]}



def tracking_scenario(scenario: Scenario, localizer: str = "colour") -> Scenario:
    """The scenario with both sensors and their localisers, the arm on the oracle."""
    scenario = copy.deepcopy(scenario)
    scenario.predictor.name = "oracle"
    scenario.perception.localizer = localizer
    scenario.perception.radar = True
    return scenario


def manifest_config(scenario: Scenario, config: TrajectoryDataConfig) -> dict:
    """The config as the manifest records it, with the sensors that made the tracks."""
    scenario = tracking_scenario(scenario, config.localizer)
    return {**asdict(config), "object": scenario.throw.object,
            "camera": asdict(scenario.camera), "radar": asdict(scenario.radar),
            "perception": asdict(scenario.perception)}


def load_combined_splits(folders: list[Path]) -> dict[str, dict[str, np.ndarray]]:
    """The splits of one or more trajectory datasets, each split concatenated in order.

    Every folder is checked as `load_splits` checks one; the arrays have the same shapes
    in every trajectory dataset (tracks padded to MAX_POINTS), so tracks of different
    localisers (the colour filter's and the CNN's, say) train one predictor together.
    """
    loaded = [load_splits(folder, KIND) for folder in folders]
    return {split: {key: np.concatenate([splits[split][key] for splits in loaded])
                    for key in loaded[0][split]}
            for split in loaded[0]}


def dataset_summary(folder: Path) -> dict:
    """Which tracks a trajectory dataset holds: folder, seed, localiser, object, splits."""
    manifest = read_manifest(folder)
    config = manifest["config"]
    return {"folder": str(folder), "seed": config.get("seed"),
            "localizer": config.get("localizer", "colour"),
            "object": config.get("object", "piglet"), "splits": manifest["splits"]}
