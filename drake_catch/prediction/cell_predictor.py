"""The cell's prediction step: the registry's predictor for `predictor.name`, wired.

A predictor reads what its registry entry lists (the track, or the plant's kinematics
and the thrown object's contact, for the oracle) and publishes `intercept`.
"""

from __future__ import annotations

from collections.abc import Callable

from pydrake.systems.framework import DiagramBuilder, OutputPort

from drake_catch.registry import PREDICTORS, PredictorBuildContext
from drake_catch.scenario import Scenario, ScenarioError
from drake_catch.world.cell_world import CellWorld


def add_predictor(builder: DiagramBuilder, world: CellWorld, track, scenario: Scenario,
                  travel_time_s: Callable[..., float]):
    """The predictor system, named `<name>_predictor`, with every input it lists wired."""
    sources = {"track": None if track is None else lambda: track.GetOutputPort("track"),
               "body_poses": world.plant.get_body_poses_output_port,
               "body_spatial_velocities": world.plant.get_body_spatial_velocities_output_port,
               "piglet_contact": lambda: world.thrown_contact}
    return add_predictor_on(builder, scenario, sources, world.nominal_drag_per_m,
                            world.thrown.index(), travel_time_s)


def add_predictor_on(builder: DiagramBuilder, scenario: Scenario,
                     sources: dict[str, Callable[[], OutputPort] | None],
                     nominal_drag_per_m: float, thrown_body_index,
                     travel_time_s: Callable[..., float], where: str = "this cell"):
    """The predictor on the given sources (input name -> port; None: not in `where`)."""
    name = scenario.predictor.name
    entry = PREDICTORS[name]
    if entry.needs_track and sources.get("track") is None:
        raise ScenarioError(f"predictor.name = {name!r} needs a localiser; "
                            "perception.localizer = 'none' gives it no track")
    missing = [input_name for input_name in entry.inputs if sources.get(input_name) is None]
    if missing:
        raise ScenarioError(f"predictor.name = {name!r} reads {', '.join(missing)}, which "
                            f"{where} does not have")
    context = PredictorBuildContext(scenario=scenario,
                                    nominal_drag_per_m=nominal_drag_per_m,
                                    thrown_body_index=thrown_body_index,
                                    travel_time_s=travel_time_s)
    predictor = builder.AddNamedSystem(f"{name}_predictor", entry.build(context))
    for input_name in entry.inputs:
        builder.Connect(sources[input_name](), predictor.GetInputPort(input_name))
    return predictor
