"""Which sensor streams a scenario's cell has: one answer for the station and the catcher."""

from __future__ import annotations

from drake_catch.registry import LOCALIZERS
from drake_catch.scenario import Scenario, resolve_localizer


def sensor_streams(scenario: Scenario) -> tuple[str, ...]:
    """The streams `sensors.cell_sensors.add_sensors` makes for this scenario, in order."""
    localizer = resolve_localizer(scenario)
    streams = []
    if localizer in LOCALIZERS:
        streams.append("camera")
        if scenario.perception.side_camera:
            streams.append("side_camera")
    if localizer != "none" and scenario.perception.radar:
        streams.append("radar")
    return tuple(streams)
