"""The catcher: everything of the cell that runs on a lab's computer, as one Diagram.

The localisers on the sensor streams, the track, the predictor, the paper's velocity
controller, differential IK and the PandaGuard, the last system before the robot. It
knows the arm only from `lcmt_panda_status` (`hardware.StatusKinematics`: the basket's
pose by forward kinematics on the controller's own model of the arm) and the world only
from the sensor streams, so it runs unchanged on the simulated station or a real cell.
Exported: inputs `panda_status` and one per stream (`camera`, `side_camera`, `radar`);
outputs `intercept`, `velocity_commanded`, `guard_state` and `track`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from drake import lcmt_panda_status
from pydrake.common.value import AbstractValue
from pydrake.lcm import DrakeLcmInterface
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Demultiplexer, PassThrough

from drake_catch.contracts import NoFrame, RadarFrame, SensorOutputs
from drake_catch.control.cell_control import arm_travel_time_model, plan_arm
from drake_catch.control.diff_ik import DifferentialIkCommander
from drake_catch.control.velocity_controller import VelocityController
from drake_catch.hardware.panda_guard import PANDA_JOINTS, PandaGuard
from drake_catch.hardware.status_kinematics import StatusKinematics
from drake_catch.lcm_cell.streams import sensor_streams
from drake_catch.perception.cell_perception import add_perception
from drake_catch.prediction.cell_predictor import add_predictor_on
from drake_catch.registry import PREDICTORS
from drake_catch.scenario import PandaGuardConfig, Scenario, ScenarioError
from drake_catch.seeding import seed_all
from drake_catch.world.aerodynamics import nominal_drag_per_m
from drake_catch.world.models import BASKET_CENTER_FRAME

# What each stream's input holds before its first frame arrives.
_BEFORE_FIRST = {"camera": NoFrame(), "side_camera": NoFrame(),
                 "radar": RadarFrame(-1.0, -1)}


@dataclass
class Catcher:
    """The catcher's diagram and what its runner needs of it."""

    scenario: Scenario
    diagram: Diagram
    streams: tuple[str, ...]
    guard: PandaGuard
    _simulator: Simulator | None = field(default=None, repr=False)

    def simulator(self) -> Simulator:
        if self._simulator is None:
            self._simulator = Simulator(self.diagram)
        return self._simulator

    def reset(self, seed: int) -> None:
        """A new throw from t = 0: every state at its default, every draw seeded."""
        simulator = self.simulator()
        context = simulator.get_mutable_context()
        self.diagram.SetDefaultContext(context)
        context.SetTime(0.0)
        seed_all(self.diagram, context, seed)
        for name in ("panda_status", *self.streams):
            self.diagram.GetInputPort(name).FixValue(context, AbstractValue.Make(
                lcmt_panda_status() if name == "panda_status" else _BEFORE_FIRST[name]))
        simulator.Initialize()


def check_catcher_scenario(scenario: Scenario) -> None:
    """ScenarioError unless a catcher can run the scenario's pipeline from sensors alone."""
    name = scenario.predictor.name
    truth = [input_name for input_name in PREDICTORS[name].inputs if input_name != "track"]
    if truth:
        raise ScenarioError(f"predictor.name = {name!r} reads the simulator's truth"
                            f" ({', '.join(truth)}), which a catcher does not have: choose"
                            " a predictor that reads the track (--predictor ekf, ballistic"
                            " or cnn)")
    if not sensor_streams(scenario):
        raise ScenarioError("perception.localizer = 'none': a catcher sees the world only"
                            " through its sensors, and this scenario gives it none")


def build_catcher(scenario: Scenario, guard: PandaGuardConfig,
                  lcm: DrakeLcmInterface | None = None) -> Catcher:
    """The catcher for a scenario; the guard sends its commands on `lcm` (none: dry run)."""
    check_catcher_scenario(scenario)
    builder = DiagramBuilder()
    arm = plan_arm(scenario)
    streams = sensor_streams(scenario)
    outputs = {}
    for name in streams:
        received = builder.AddNamedSystem(f"{name}_received", PassThrough(
            AbstractValue.Make(_BEFORE_FIRST[name])))
        builder.ExportInput(received.get_input_port(), name)
        outputs[name] = received.get_output_port()
    sensors = SensorOutputs(camera_frame=outputs.get("camera"),
                            side_camera_frame=outputs.get("side_camera"),
                            radar_frame=outputs.get("radar"))
    track = add_perception(builder, sensors, scenario)
    predictor = add_predictor_on(
        builder, scenario, {"track": None if track is None else
                            lambda: track.GetOutputPort("track")},
        nominal_drag_per_m(scenario), None, arm_travel_time_model(scenario, arm),
        where="a catcher (it sees the world only through the sensors)")
    status = builder.AddNamedSystem("panda_status_received", PassThrough(
        AbstractValue.Make(lcmt_panda_status())))
    builder.ExportInput(status.get_input_port(), "panda_status")
    kinematics = builder.AddNamedSystem("status_kinematics",
                                        StatusKinematics(arm.plant, arm.q_home))
    builder.Connect(status.get_output_port(), kinematics.GetInputPort("panda_status"))
    basket = arm.plant.GetBodyByName("basket")
    X_BC = arm.plant.GetFrameByName(BASKET_CENTER_FRAME).GetFixedPoseInBodyFrame()
    controller = builder.AddNamedSystem("velocity_controller", VelocityController(
        scenario.controller, basket.index(), X_BC, arm.home_xy_m, arm.R_WC_home))
    builder.Connect(predictor.GetOutputPort("intercept"), controller.GetInputPort("intercept"))
    builder.Connect(kinematics.GetOutputPort("body_poses"),
                    controller.GetInputPort("body_poses"))
    diff_ik = builder.AddNamedSystem("differential_ik", DifferentialIkCommander(
        arm.plant, BASKET_CENTER_FRAME, scenario.diff_ik, arm.q_home,
        scenario.controller.rate_hz))
    builder.Connect(controller.GetOutputPort("V_WC_desired"), diff_ik.GetInputPort("V_WC_desired"))
    split = builder.AddNamedSystem("desired_velocity", Demultiplexer([PANDA_JOINTS,
                                                                      PANDA_JOINTS]))
    builder.Connect(diff_ik.GetOutputPort("desired_state"), split.get_input_port())
    panda_guard = builder.AddNamedSystem("panda_guard", PandaGuard(guard, lcm))
    builder.Connect(split.get_output_port(1), panda_guard.GetInputPort("velocity_desired"))
    builder.Connect(status.get_output_port(), panda_guard.GetInputPort("panda_status"))
    builder.ExportOutput(predictor.GetOutputPort("intercept"), "intercept")
    builder.ExportOutput(panda_guard.GetOutputPort("velocity_commanded"), "velocity_commanded")
    builder.ExportOutput(panda_guard.GetOutputPort("guard_state"), "guard_state")
    if track is not None:
        builder.ExportOutput(track.GetOutputPort("track"), "track")
    diagram = builder.Build()
    diagram.set_name("catcher")
    return Catcher(scenario=scenario, diagram=diagram, streams=streams, guard=panda_guard)

