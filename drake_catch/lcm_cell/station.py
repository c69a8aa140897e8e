"""The station: everything of the cell that a lab's hardware is, as one Diagram.

The plant (Panda, basket, the thrown object, the room), the thrower, air drag, the
sensors' physics and rendering (D435, optional side camera, IWR1443), a simulated
drake-franka-driver in velocity mode with the joint controller behind it, and the judge.
Exported: inputs `panda_command` (lcmt_panda_command) and `intercept` (the catcher's
estimate, for the judge); outputs `panda_status` (lcmt_panda_status) and one per sensor
stream (`camera`, `side_camera`, `radar`: the sensor models' own values).
"""

from __future__ import annotations

from dataclasses import dataclass

from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import PassThrough

from drake_catch.cell import ThrownDiagram
from drake_catch.contracts import intercept_model_value
from drake_catch.control.cell_control import add_joint_control, plan_arm
from drake_catch.judge import add_judge
from drake_catch.lcm_cell.simulated_driver import SimulatedPandaDriver
from drake_catch.lcm_cell.streams import sensor_streams
from drake_catch.registry import LOCALIZERS
from drake_catch.scenario import Scenario, resolve_localizer
from drake_catch.sensors.cell_sensors import add_sensors
from drake_catch.world.cell_world import add_world


@dataclass
class Station(ThrownDiagram):
    """The station's diagram and what its runner needs of it: its streams, by name."""

    streams: tuple[str, ...] = ()


def build_station(scenario: Scenario) -> Station:
    """The station for a scenario: world, sensors, the simulated Panda and the judge."""
    builder = DiagramBuilder()
    arm = plan_arm(scenario)
    world = add_world(builder, scenario, arm.q_home,
                      with_render_scene=resolve_localizer(scenario) in LOCALIZERS)
    sensors = add_sensors(builder, world, scenario)
    panda = world.instances.robot.panda
    driver = builder.AddNamedSystem("panda_driver", SimulatedPandaDriver(arm.q_home))
    torque = add_joint_control(builder, world, arm, scenario,
                               driver.GetOutputPort("desired_state"),
                               driver.GetOutputPort("desired_acceleration"))
    builder.Connect(world.plant.get_state_output_port(panda), driver.GetInputPort("panda_state"))
    builder.Connect(torque.get_output_port(), driver.GetInputPort("torque_commanded"))
    builder.Connect(world.panda_external_torque, driver.GetInputPort("torque_external"))
    builder.ExportInput(driver.GetInputPort("panda_command"), "panda_command")
    builder.ExportOutput(driver.GetOutputPort("panda_status"), "panda_status")
    intercept = builder.AddNamedSystem("intercept_received", PassThrough(intercept_model_value()))
    builder.ExportInput(intercept.get_input_port(), "intercept")
    judge = add_judge(builder, world, arm.plant, intercept.get_output_port(), scenario.judge,
                      scenario.simulation.time_step_s)
    ports = sensors.outputs()
    stream_ports = {"camera": ports.camera_frame, "side_camera": ports.side_camera_frame,
                    "radar": ports.radar_frame}
    streams = tuple(name for name, port in stream_ports.items() if port is not None)
    if streams != sensor_streams(scenario):  # the catcher decides from the same scenario
        raise AssertionError(f"the station has streams {streams}, the catcher expects"
                             f" {sensor_streams(scenario)}")
    for name in streams:
        builder.ExportOutput(stream_ports[name], name)
    diagram = builder.Build()
    diagram.set_name("station")
    return Station(scenario=scenario, diagram=diagram, plant=world.plant, judge=judge,
                   figure=world.figure, streams=streams,
                   drag_constant_per_m=world.nominal_drag_per_m)
