"""The localisers and predictors by name: one registry each, for the whole package.

`perception.localizer` and `predictor.name` name an entry here; the cell builds the
entry's system, the CLI offers the names, the scenario validates against them, the
experiments' pipelines pair them (`localizer+predictor`) and the evaluate commands run
them. A built-in entry names its factory as "module:attribute", imported only when that
entry is built, so a run that never builds a CNN never imports torch, and this module
(the base layer) imports no system.

A new one is registered from outside the package, without touching it:

- in the running process: `register_predictor(PredictorEntry(...))` (or
  `register_localizer`), with a callable factory;
- for every process (experiment workers, Ray), from an installed distribution: an entry
  point in group `drake_catch.predictors` (or `drake_catch.localizers`) whose object is
  the entry, loaded when the registry is first read.

A localiser factory is `(perception, camera, X_PC_believed) -> FrameLocalizer`: a system
with input `frame` and output `detection`. A predictor factory is
`(PredictorBuildContext) -> system` with output `intercept`, and the inputs its entry
lists (`track`, or the plant's `body_poses`, `body_spatial_velocities` and the thrown
object's `piglet_contact`).
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass
from importlib.metadata import entry_points
from typing import Any, Generic, TypeVar

LOCALIZER_GROUP = "drake_catch.localizers"
PREDICTOR_GROUP = "drake_catch.predictors"
# What a predictor's inputs may be; the cell connects each one it lists.
PREDICTOR_INPUTS = ("track", "body_poses", "body_spatial_velocities", "piglet_contact")


def resolve_factory(factory: str | Callable) -> Callable:
    """A callable factory as given, or the attribute a "module:attribute" string names."""
    if callable(factory):
        return factory
    module, _, attribute = factory.partition(":")
    return getattr(importlib.import_module(module), attribute)


@dataclass(frozen=True)
class LocalizerEntry:
    """A camera localiser: how to build it and what the camera must give it.

    `sees_every_frame`: the camera renders every frame for it. The colour filter learns
    nothing from a frame without the toy in view, so the camera may skip those; a learned
    localiser must see them to tell that the toy is absent.
    """

    name: str
    factory: str | Callable[..., Any]
    system_name: str
    sees_every_frame: bool
    description: str = ""

    def build(self, perception, camera, X_PC_believed):
        """The localiser system for this camera, seeing through the believed pose."""
        return resolve_factory(self.factory)(perception, camera, X_PC_believed)


@dataclass(frozen=True)
class PredictorBuildContext:
    """What the cell knows that a predictor may need, beyond its own config."""

    scenario: Any  # drake_catch.scenario.Scenario
    nominal_drag_per_m: float  # the thrown object's k (world.aerodynamics)
    thrown_body_index: Any  # the thrown object's BodyIndex in the plant
    # The arm's travel time (start_xy_m, goal_xy_m, tolerance_m) -> s, the velocity
    # controller's own law, for a policy that decides when the arm must start.
    travel_time_s: Callable[..., float]


@dataclass(frozen=True)
class PredictorEntry:
    """A predictor: how to build it, which inputs it reads, how to run it offline.

    `offline_estimator`, if given, is `(drag_per_m, min_points) -> (Track -> answer)`,
    the same estimate without the diagram, for recorded throws (`evaluate-predictors`).
    """

    name: str
    factory: str | Callable[..., Any]
    inputs: tuple[str, ...] = ("track",)
    description: str = ""
    offline_estimator: str | Callable[..., Any] | None = None

    def __post_init__(self) -> None:
        unknown = [name for name in self.inputs if name not in PREDICTOR_INPUTS]
        if unknown:
            raise ValueError(f"predictor {self.name!r}: unknown inputs {unknown}; expected "
                             f"some of {', '.join(PREDICTOR_INPUTS)}")

    @property
    def needs_track(self) -> bool:
        """It predicts from the localisers' track (so it needs a localiser)."""
        return "track" in self.inputs

    def build(self, context: PredictorBuildContext):
        return resolve_factory(self.factory)(context)


Entry = TypeVar("Entry", LocalizerEntry, PredictorEntry)


class Registry(Generic[Entry]):
    """Entries by name, in registration order; entry points join on first read."""

    def __init__(self, kind: str, group: str, entry_type: type) -> None:
        self._kind, self._group, self._type = kind, group, entry_type
        self._entries: dict[str, Entry] = {}
        self._entry_points_loaded = False

    def register(self, entry: Entry, replace: bool = False) -> Entry:
        """Adds `entry`; a name taken by another entry is an error unless `replace`."""
        if not isinstance(entry, self._type):
            raise TypeError(f"a {self._kind} entry must be a {self._type.__name__}, "
                            f"got {type(entry).__name__}")
        if entry.name in self._entries and not replace and self._entries[entry.name] != entry:
            raise ValueError(f"{self._kind} {entry.name!r} is already registered")
        self._entries[entry.name] = entry
        return entry

    def unregister(self, name: str) -> None:
        self._entries.pop(name, None)

    def _load_entry_points(self) -> None:
        if self._entry_points_loaded:
            return
        self._entry_points_loaded = True
        for point in entry_points(group=self._group):
            self.register(point.load(), replace=True)

    def names(self) -> tuple[str, ...]:
        self._load_entry_points()
        return tuple(self._entries)

    def __contains__(self, name: str) -> bool:
        return name in self.names()

    def __getitem__(self, name: str) -> Entry:
        self._load_entry_points()
        if name not in self._entries:
            raise KeyError(f"unknown {self._kind} {name!r}; registered: "
                           f"{', '.join(self._entries)}")
        return self._entries[name]


LOCALIZERS: Registry[LocalizerEntry] = Registry("localizer", LOCALIZER_GROUP, LocalizerEntry)
PREDICTORS: Registry[PredictorEntry] = Registry("predictor", PREDICTOR_GROUP, PredictorEntry)


def register_localizer(entry: LocalizerEntry, replace: bool = False) -> LocalizerEntry:
    return LOCALIZERS.register(entry, replace)


def register_predictor(entry: PredictorEntry, replace: bool = False) -> PredictorEntry:
    return PREDICTORS.register(entry, replace)


# The paper's and ours.
register_localizer(LocalizerEntry(
    "colour", "drake_catch.perception.colour_filter:ColourFilterLocalizer", "colour_filter",
    sees_every_frame=False, description="the paper's HSV colour filter"))
register_localizer(LocalizerEntry(
    "cnn", "drake_catch.perception.cnn_localizer:CnnLocalizer", "cnn_localizer",
    sees_every_frame=True, description="the paper's learned localiser"))
register_localizer(LocalizerEntry(
    "cnn_mask", "drake_catch.perception.cnn_mask_localizer:CnnMaskLocalizer",
    "cnn_mask_localizer", sees_every_frame=True,
    description="ours: a CNN marks the toy's pixels, depth from the depth image"))

register_predictor(PredictorEntry(
    "oracle", "drake_catch.prediction.oracle:make_oracle_predictor",
    inputs=("body_poses", "body_spatial_velocities", "piglet_contact"),
    description="ground truth, behind the same latency"))
register_predictor(PredictorEntry(
    "ballistic", "drake_catch.prediction.ballistic:build_ballistic_predictor",
    description="the paper's least-squares fit",
    offline_estimator="drake_catch.prediction.ballistic:offline_ballistic"))
register_predictor(PredictorEntry(
    "ekf", "drake_catch.prediction.ekf:build_ekf_predictor",
    description="ours: a drag-aware extended Kalman filter",
    offline_estimator="drake_catch.prediction.ekf:offline_ekf"))
register_predictor(PredictorEntry(
    "cnn", "drake_catch.prediction.cnn:build_cnn_predictor",
    description="the paper's learned predictor",
    offline_estimator="drake_catch.prediction.cnn:offline_cnn"))


# The localiser names a scenario takes: "auto" (colour for a track predictor, none
# otherwise), every camera localiser, and "none" (no camera, no radar).
def localizer_choices() -> tuple[str, ...]:
    return ("auto", *LOCALIZERS.names(), "none")


def track_predictors() -> tuple[str, ...]:
    return tuple(name for name in PREDICTORS.names() if PREDICTORS[name].needs_track)
