"""The cell's prediction step: the registry's predictor for `predictor.name`, wired.

A predictor reads what its registry entry lists (the track, or the plant's kinematics
and the thrown object's contact, for the oracle) and publishes `intercept`.
"""

from __future__ import annotations

from collections.abc import Callable

from pydrake.systems.framework import DiagramBuilder

from drake_catch.registry import PREDICTORS, PredictorBuildContext
from drake_catch.scenario import Scenario, ScenarioError
from drake_catch.world.cell_world import CellWorld


def add_predictor(builder: DiagramBuilder, world: CellWorld, track, scenario: Scenario,
                  travel_time_s: Callable[..., float]):
    """The predictor system, named `<name>_predictor`, with every input it lists wired."""
    name = scenario.predictor.name
    entry = PREDICTORS[name]
    if entry.needs_track and track is None:
        raise ScenarioError(f"predictor.name = {name!r} needs a localiser; "
                            "perception.localizer = 'none' gives it no track")
    context = PredictorBuildContext(scenario=scenario,
                                    nominal_drag_per_m=world.nominal_drag_per_m,
                                    thrown_body_index=world.thrown.index(),
                                    travel_time_s=travel_time_s)
    predictor = builder.AddNamedSystem(f"{name}_predictor", entry.build(context))
    sources = {"track": lambda: track.GetOutputPort("track"),
               "body_poses": world.plant.get_body_poses_output_port,
               "body_spatial_velocities": world.plant.get_body_spatial_velocities_output_port,
               "piglet_contact": lambda: world.thrown_contact}
    for input_name in entry.inputs:
        builder.Connect(sources[input_name](), predictor.GetInputPort(input_name))
    return predictor
