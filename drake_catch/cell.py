"""build_cell(): the whole catching cell as one Drake Diagram, wired in one place.

    MultibodyPlant + SceneGraph  (Panda + basket, Piglet, floor, walls)  <- ThrowerFigure
      | body poses, velocities, contacts     ^ applied forces     ^ Panda actuation
      v                                      |                    |
    RgbdSensor -> CameraModel -> colour | cnn | cnn_mask localiser -----+   |
    side RgbdSensor -> CameraModel -> ColourFilterLocalizer (optional) --+   |
    RadarModel <- thrower reflectors -> RadarFilter --------------------+-> TrackCollector
                                                                           | track
    OraclePredictor | Ballistic | Ekf | Cnn (TrackPredictor) <-------------+
      | intercept (InterceptEstimate | NoEstimate)
      v
    VelocityController (1 kHz) -> DifferentialIkCommander -> InverseDynamicsController
      -> Saturation -> plant;    AirDrag -> plant;    CatchJudge reads everything
      (the arm's generalized contact forces too: Franka's safety layer, robot_safety)
    plant contact results -> ContactSensor (Piglet touches anything) -> CatchJudge, Oracle
    MeshcatVisualizer + PlaybackMarkers (optional), FrameWriter (optional)

As Drake's MakeHardwareStation does, build_cell is a short sequence of named steps,
each in the module of its layer: the arm's model and home (control.cell_control), the
world (world.cell_world), the sensors (sensors.cell_sensors), the localisers and track
(perception.cell_perception), the predictor (prediction.cell_predictor), the arm's
control, the judge (judge.add_judge), the agent's ports (agent) and the playback.

The RgbdSensor renders a second SceneGraph that holds a never-simulated twin of the
plant, posed from the plant's state by MultibodyPositionToGeometryPose, and the figure's
perception geometry (world.render_scene: renders only cost pose updates when taken).

A localiser or predictor is whatever drake_catch.registry names: a localiser any system
with a `frame` input and a `detection` output of `Detection | NoDetection`, a predictor
any system with an `intercept` output of `InterceptEstimate | NoEstimate`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from pydrake.common.eigen_geometry import Quaternion
from pydrake.geometry import Meshcat, MeshcatVisualizer
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import Context, Diagram, DiagramBuilder

from drake_catch.agent import (
    AgentConfig,
    AgentGoal,
    AgentVelocityController,
    add_agent_observation,
)
from drake_catch.contracts import Track
from drake_catch.control.cell_control import add_arm_control, arm_travel_time_model, plan_arm
from drake_catch.control.velocity_controller import VelocityController
from drake_catch.frames import X_WP, paper_to_world_vector
from drake_catch.judge import CatchJudge, add_judge
from drake_catch.perception.cell_perception import add_perception
from drake_catch.perception.track import TrackCollector
from drake_catch.playback import add_detections, add_playback, clear_markers
from drake_catch.prediction.cell_predictor import add_predictor
from drake_catch.registry import LOCALIZERS
from drake_catch.results import ThrowResult, summarise_perception
from drake_catch.scenario import Scenario, resolve_localizer
from drake_catch.seeding import seed_all
from drake_catch.sensors.camera_model import CameraModel
from drake_catch.sensors.cell_sensors import add_sensors
from drake_catch.world.cell_world import add_world
from drake_catch.world.render_scene import RenderScene
from drake_catch.world.thrower import Throw, sample_throw
from drake_catch.world.thrower_figure import ReleaseState, ThrowerFigure


@dataclass
class ThrownDiagram:
    """A diagram with the plant, the thrower and the judge: what one seeded throw needs.

    The in-process cell is one; so is the station of the cell split over LCM.
    """

    scenario: Scenario
    diagram: Diagram
    plant: MultibodyPlant
    judge: CatchJudge
    figure: ThrowerFigure
    drag_constant_per_m: float
    _simulator: Simulator | None = field(default=None, init=False, repr=False)

    @property
    def piglet(self):
        """The thrown object's body (Piglet, unless the scenario throws another)."""
        return self.plant.GetBodyByName(self.scenario.throw.object)

    def sample_throw(self, distance_m: float, seed: int) -> Throw:
        """A throw of this scenario's thrower, reproducible from `seed`."""
        return sample_throw(self.scenario.throw, distance_m,
                            np.asarray(self.scenario.robot.home_xy_m),
                            self.drag_constant_per_m, seed)

    def simulator(self) -> Simulator:
        if self._simulator is None:
            self._simulator = Simulator(self.diagram)
            self._simulator.set_monitor(self.judge.monitor)
        return self._simulator

    def reset(self, throw: Throw) -> None:
        """Puts the arm at home and Piglet at its release state, at t = 0."""
        simulator = self.simulator()
        context = simulator.get_mutable_context()
        self.diagram.SetDefaultContext(context)
        context.SetTime(0.0)
        seed_all(self.diagram, context, throw.seed)
        self.figure.set_release(self.figure.GetMyMutableContextFromRoot(context),
                                ReleaseState(tuple(throw.position_m), tuple(throw.velocity_m_s)))
        plant_context = self.plant.GetMyMutableContextFromRoot(context)
        X_PB = RigidTransform(_quaternion(throw.orientation_wxyz), throw.position_m)
        self.plant.SetFreeBodyPose(plant_context, self.piglet, X_WP @ X_PB)
        self.plant.SetFreeBodySpatialVelocity(
            plant_context, self.piglet,
            SpatialVelocity(w=paper_to_world_vector(throw.angular_velocity_rad_s),
                            v=paper_to_world_vector(throw.velocity_m_s)))


@dataclass
class CatchCell(ThrownDiagram):
    """The built diagram and handles to the parts a caller needs."""

    predictor: object = None
    controller: VelocityController | None = None
    q_home: np.ndarray | None = None
    track: TrackCollector | None = None
    camera_model: CameraModel | None = None
    meshcat: Meshcat | None = None
    visualizer: MeshcatVisualizer | None = None
    render_scene: RenderScene | None = None

    def simulate(self, throw: Throw, record: bool = False,
                 observer: Callable[[Context], None] | None = None) -> ThrowResult:
        """Runs one throw until the judge decides; records to Meshcat if asked.

        `observer`, if given, is called with the root context after every simulator
        step, to look at signals the result does not keep (tests, diagnostics).
        """
        self.reset(throw)
        simulator = self.simulator()
        if observer is not None:
            def monitor(root_context):
                observer(root_context)
                return self.judge.monitor(root_context)
            simulator.set_monitor(monitor)
        try:
            return self._run(simulator, record)
        finally:
            if observer is not None:
                simulator.set_monitor(self.judge.monitor)

    def _run(self, simulator: Simulator, record: bool) -> ThrowResult:
        if record:
            if self.meshcat is None:
                raise ValueError("this cell was built without Meshcat; pass meshcat=")
            clear_markers(self.meshcat)
            self.visualizer.DeleteRecording()
            self.visualizer.StartRecording(False)
        simulator.Initialize()
        simulator.AdvanceTo(self.scenario.judge.timeout_s + 0.01)
        root = simulator.get_context()
        if record:
            add_detections(self.meshcat, self.final_track(root))
            self.visualizer.StopRecording()
            self.visualizer.PublishRecording()
        return ThrowResult(
            outcome=self.judge.outcome(self.judge.GetMyContextFromRoot(root)),
            perception=summarise_perception(self.final_track(root), self.final_estimate(root),
                                            self.judge.judge_state(
                                                self.judge.GetMyContextFromRoot(root))))

    def final_track(self, root_context) -> Track:
        """The throw's track: the longest one the collector has seen."""
        if self.track is None:
            return Track()
        tracks = self.track.all_tracks(self.track.GetMyContextFromRoot(root_context))
        return max(tracks, key=lambda track: len(track.detections))

    def final_estimate(self, root_context):
        return self.predictor.GetOutputPort("intercept").Eval(
            self.predictor.GetMyContextFromRoot(root_context))


def _quaternion(wxyz: np.ndarray) -> Quaternion:
    return Quaternion(np.asarray(wxyz, dtype=float))


def build_cell(scenario: Scenario, meshcat: Meshcat | None = None,
               frames_dir: Path | None = None, agent: AgentConfig | None = None) -> CatchCell:
    """The catching cell, one named step per part, each from the module of its layer.

    With `agent`, an outside agent acts in place of the predictor's goal or of the
    velocity law through the exported input `action`, and sees the exported output
    `observation` (drake_catch.agent; drake_catch.gym builds its environment on it).
    """
    builder = DiagramBuilder()
    arm = plan_arm(scenario)
    world = add_world(builder, scenario, arm.q_home,
                      with_render_scene=resolve_localizer(scenario) in LOCALIZERS)
    sensors = add_sensors(builder, world, scenario, writes_frames=frames_dir is not None)
    sensor_outputs = sensors.outputs()
    track = add_perception(builder, sensor_outputs, scenario, frames_dir)
    predictor = add_predictor(builder, world, track, scenario,
                              arm_travel_time_model(scenario, arm))
    goal_port, controller_type = _goal_and_controller(builder, predictor, agent)
    controller = add_arm_control(builder, world, arm, goal_port, scenario, controller_type)
    if controller_type is AgentVelocityController:
        builder.ExportInput(controller.GetInputPort("action"), "action")
    judge = add_judge(builder, world, arm.plant, goal_port, scenario.judge,
                      scenario.simulation.time_step_s)
    if agent is not None:
        add_agent_observation(builder, world, track, sensor_outputs.camera_frame, agent)
    visualizer = None
    if meshcat is not None:
        visualizer = add_playback(builder, world, predictor.GetOutputPort("intercept"),
                                  meshcat, arm.home_xy_m, scenario.playback)
    diagram = builder.Build()
    diagram.set_name("catching_cell")
    return CatchCell(scenario=scenario, diagram=diagram, plant=world.plant, judge=judge,
                     predictor=predictor, controller=controller, q_home=arm.q_home,
                     drag_constant_per_m=world.nominal_drag_per_m, figure=world.figure,
                     track=track, camera_model=sensors.camera, meshcat=meshcat,
                     visualizer=visualizer, render_scene=world.render)


def _goal_and_controller(builder: DiagramBuilder, predictor, agent: AgentConfig | None):
    """The goal port (the predictor's, or the agent's) and the velocity controller type."""
    if agent is not None and agent.action == "goal":
        agent_goal = builder.AddNamedSystem("agent_goal", AgentGoal())
        builder.ExportInput(agent_goal.GetInputPort("action"), "action")
        return agent_goal.GetOutputPort("intercept"), VelocityController
    if agent is not None:
        return predictor.GetOutputPort("intercept"), AgentVelocityController
    return predictor.GetOutputPort("intercept"), VelocityController
