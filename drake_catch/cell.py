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
    SceneGraph queries -> ContactSensor (Piglet touches anything) -> CatchJudge, Oracle
    MeshcatVisualizer + PlaybackMarkers (optional), FrameWriter (optional)

The RgbdSensor renders a second SceneGraph that holds a never-simulated twin of the
plant, posed from the plant's state by MultibodyPositionToGeometryPose, and the figure's
perception geometry (sensors.render_scene: renders only cost pose updates when taken).

A predictor is any system with an `intercept` output of `InterceptEstimate | NoEstimate`;
a localiser any system with a `detection` output of `Detection | NoDetection`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from pydrake.common.eigen_geometry import Quaternion
from pydrake.geometry import (
    CollisionFilterDeclaration,
    Meshcat,
    MeshcatVisualizer,
    MeshcatVisualizerParams,
    Role,
)
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlant, MultibodyPlantConfig
from pydrake.systems.analysis import Simulator
from pydrake.systems.controllers import InverseDynamicsController
from pydrake.systems.framework import Context, Diagram, DiagramBuilder
from pydrake.systems.primitives import Saturation

from drake_catch.agent import AgentConfig, AgentGoal, AgentObservation, AgentVelocityController
from drake_catch.contracts import Sensor, Track
from drake_catch.control.diff_ik import DifferentialIkCommander
from drake_catch.control.home_pose import basket_pose_at, make_robot_plant, solve_home_posture
from drake_catch.control.velocity_controller import VelocityController, travel_time_model
from drake_catch.frames import X_WP, paper_to_world_vector
from drake_catch.judge import CatchJudge
from drake_catch.perception.colour_filter import ColourFilterLocalizer
from drake_catch.perception.frame_writer import FrameWriter
from drake_catch.perception.localizers import CAMERA_LOCALIZER_KINDS, make_camera_localizer
from drake_catch.perception.radar_filter import RadarFilter
from drake_catch.perception.track import TrackCollector
from drake_catch.playback import PlaybackMarkers, add_detections, clear_markers, set_up_scene
from drake_catch.prediction.ballistic import make_ballistic_predictor
from drake_catch.prediction.cnn import make_cnn_predictor
from drake_catch.prediction.ekf import make_ekf_predictor
from drake_catch.prediction.oracle import OraclePredictor
from drake_catch.prediction.publish_policy import PublishPolicy
from drake_catch.results import ThrowResult, summarise_perception
from drake_catch.robot_safety import EndEffectorWrenchEstimator
from drake_catch.scenario import (
    CAMERA_LOCALIZERS,
    DepthCameraConfig,
    Scenario,
    ScenarioError,
    resolve_localizer,
)
from drake_catch.scenario.objects import OBJECTS
from drake_catch.seeding import seed_all
from drake_catch.sensors.camera import add_rgbd_sensor
from drake_catch.sensors.camera_model import CameraModel
from drake_catch.sensors.radar import RadarModel
from drake_catch.sensors.render_scene import RenderScene, add_render_scene
from drake_catch.world.aerodynamics import nominal_drag_per_m
from drake_catch.world.air_drag import AirDrag
from drake_catch.world.basket_mount import MountReactionTorque, RailReboundDamper
from drake_catch.world.contact import ContactSensor
from drake_catch.world.models import BASKET_CENTER_FRAME, add_catching_cell_models
from drake_catch.world.mounting import believed_pose, camera_mount, radar_pose_in_paper
from drake_catch.world.strip_drag import StripDrag
from drake_catch.world.thrower import Throw, sample_throw
from drake_catch.world.thrower_figure import ReleaseState, ThrowerFigure


@dataclass
class CatchCell:
    """The built diagram and handles to the parts a caller needs."""

    scenario: Scenario
    diagram: Diagram
    plant: MultibodyPlant
    judge: CatchJudge
    predictor: object
    controller: VelocityController
    q_home: np.ndarray
    drag_constant_per_m: float
    figure: ThrowerFigure
    track: TrackCollector | None = None
    camera_model: CameraModel | None = None
    meshcat: Meshcat | None = None
    visualizer: MeshcatVisualizer | None = None
    render_scene: RenderScene | None = None
    _simulator: Simulator | None = field(default=None, repr=False)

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


def _exclude_robot_collisions(plant: MultibodyPlant, scene_graph, robot_instances,
                              cell_instance) -> None:
    """The arm's self-contact and its contact with the pedestal are not modelled."""
    robot_bodies = []
    for instance in (robot_instances.panda, robot_instances.basket):
        robot_bodies += [plant.get_body(i) for i in plant.GetBodyIndices(instance)]
    cell_bodies = [plant.get_body(i) for i in plant.GetBodyIndices(cell_instance)]
    robot = plant.CollectRegisteredGeometries(robot_bodies)
    cell = plant.CollectRegisteredGeometries(cell_bodies)
    scene_graph.collision_filter_manager().Apply(
        CollisionFilterDeclaration().ExcludeWithin(robot).ExcludeBetween(robot, cell))


def _connect_kinematics(builder: DiagramBuilder, plant: MultibodyPlant, system) -> None:
    """Connects the plant's body poses and velocities to the same-named inputs."""
    builder.Connect(plant.get_body_poses_output_port(), system.GetInputPort("body_poses"))
    builder.Connect(plant.get_body_spatial_velocities_output_port(),
                    system.GetInputPort("body_spatial_velocities"))


def _add_camera(builder: DiagramBuilder, render: RenderScene, plant: MultibodyPlant, piglet,
                config: DepthCameraConfig, prefix: str, render_every_frame: bool) -> CameraModel:
    """An RgbdSensor on the render scene and its CameraModel, at the configured mount."""
    rgbd = add_rgbd_sensor(builder, render.scene_graph, config, name=f"{prefix}rgbd_sensor")
    camera_model = builder.AddNamedSystem(f"{prefix}camera_model", CameraModel(
        # MultibodyPlant labels each body's geometry with the body's index.
        config, X_WP @ camera_mount(config), piglet.index(), int(piglet.index()),
        render_every_frame=render_every_frame, salt=f"{prefix}camera"))
    builder.Connect(rgbd.color_image_output_port(), camera_model.GetInputPort("color_image"))
    builder.Connect(rgbd.depth_image_32F_output_port(),
                    camera_model.GetInputPort("depth_image_32f"))
    builder.Connect(rgbd.label_image_output_port(), camera_model.GetInputPort("label_image"))
    _connect_kinematics(builder, plant, camera_model)
    return camera_model


def build_cell(scenario: Scenario, meshcat: Meshcat | None = None,
               frames_dir: Path | None = None, agent: AgentConfig | None = None) -> CatchCell:
    """Adds every system of the catching cell and makes every connection.

    With `agent`, an outside agent acts in place of the predictor's goal or of the
    velocity law through the exported input `action`, and sees the exported output
    `observation` (drake_catch.agent; drake_catch.gym builds its environment on it).
    """
    builder = DiagramBuilder()

    # The physical world.
    plant, scene_graph = AddMultibodyPlant(
        MultibodyPlantConfig(
            time_step=scenario.simulation.time_step_s,
            discrete_contact_approximation=scenario.simulation.contact_approximation,
            # Outputs computed from the current state, not sampled at the last step:
            # a throw set into the context must not see the previous throw's contacts.
            use_sampled_output_ports=False),
        builder)
    plant.set_name("plant")
    instances = add_catching_cell_models(plant, scenario.throw.object, scenario.robot.basket_mount)
    robot, cell_instance = instances.robot, instances.cell
    plant.Finalize()
    _exclude_robot_collisions(plant, scene_graph, robot, cell_instance)
    # "piglet" below is the thrown object, whichever the scenario throws.
    piglet = plant.GetBodyByName(scenario.throw.object, instances.thrown_object)
    basket = plant.GetBodyByName("basket", robot.basket)
    X_BC = plant.GetFrameByName(BASKET_CENTER_FRAME).GetFixedPoseInBodyFrame()

    # Home posture from IK; the plant starts there.
    home_xy = np.asarray(scenario.robot.home_xy_m, dtype=float)
    q_home = np.array(solve_home_posture(
        float(home_xy[0]), float(home_xy[1]), scenario.robot.basket_tilt_deg,
        scenario.robot.posture, scenario.diff_ik.free_basket_spin,
        scenario.diff_ik.velocity_limit_fraction, scenario.robot.basket_mount.pad))
    plant.SetDefaultPositions(robot.panda, q_home)
    robot_plant, _ = make_robot_plant(scenario.robot.basket_mount.pad)
    R_WC_home = basket_pose_at(robot_plant, q_home).rotation()

    # Air drag on Piglet.
    k_drag = nominal_drag_per_m(scenario)
    thrown = OBJECTS[scenario.throw.object]
    if thrown.strips:  # an elongated body: drag by attitude, with its moment
        drag = builder.AddNamedSystem("air_drag", StripDrag(
            piglet, thrown.strips, thrown.cross_drag_coefficient,
            thrown.axial_drag_coefficient, scenario.aerodynamics.air_density_kg_m3))
        _connect_kinematics(builder, plant, drag)
    else:
        drag = builder.AddNamedSystem("air_drag", AirDrag(piglet, scenario.aerodynamics))
        builder.Connect(plant.get_body_spatial_velocities_output_port(),
                        drag.get_input_port())
    builder.Connect(drag.GetOutputPort("spatial_forces"),
                    plant.get_applied_spatial_force_input_port())

    # Whether Piglet touches anything (for the judge and the oracle).
    piglet_contact = builder.AddNamedSystem("piglet_contact", ContactSensor(
        plant.GetCollisionGeometriesForBody(piglet)))
    builder.Connect(scene_graph.get_query_output_port(),
                    piglet_contact.get_input_port())

    # The camera renders a twin of the cell on its own SceneGraph (sensors.render_scene).
    localizer = resolve_localizer(scenario)
    render = (add_render_scene(builder, plant, scenario.throw.object, scenario.robot.basket_mount)
              if localizer in CAMERA_LOCALIZERS else None)

    # The thrower, seen by the sensors (geometry only).
    figure = builder.AddNamedSystem("thrower_figure", ThrowerFigure(
        scene_graph, render.scene_graph if render else None))
    builder.Connect(figure.GetOutputPort("geometry_pose"),
                    scene_graph.get_source_pose_port(figure.source_id))
    if render is not None:
        builder.Connect(figure.GetOutputPort("render_geometry_pose"),
                        render.scene_graph.get_source_pose_port(figure.render_source_id))

    # Sensors and localisers publish time-stamped detections into the track.
    detection_ports = []
    camera_model = None
    if render is not None:
        # A learned localiser (which must tell that Piglet is absent) and the frame writer
        # see every frame; the colour filter only those that may show Piglet.
        kind = CAMERA_LOCALIZER_KINDS[localizer]
        camera_model = _add_camera(builder, render, plant, piglet, scenario.camera, "",
                                   render_every_frame=(scenario.camera.render_every_frame
                                                       or kind.sees_every_frame
                                                       or frames_dir is not None))
        X_PC_believed = believed_pose(camera_mount(scenario.camera),
                                      scenario.camera.calibration_error)
        camera_localizer = builder.AddNamedSystem(kind.system_name, make_camera_localizer(
            localizer, scenario.perception, scenario.camera, X_PC_believed))
        builder.Connect(camera_model.GetOutputPort("frame"),
                        camera_localizer.GetInputPort("frame"))
        detection_ports.append((Sensor.CAMERA, camera_localizer.GetOutputPort("detection")))
        if frames_dir is not None and localizer == "colour":
            writer = builder.AddNamedSystem("frame_writer", FrameWriter(
                frames_dir, scenario.camera, camera_localizer))
            builder.Connect(camera_model.GetOutputPort("frame"), writer.GetInputPort("frame"))
    if render is not None and scenario.perception.side_camera:
        if localizer != "colour":
            raise ScenarioError("perception.side_camera = true needs perception.localizer "
                                f"colour, not {localizer!r} (the CNN localiser knows only "
                                "the main camera's view)")
        side = scenario.side_camera
        side_model = _add_camera(builder, render, plant, piglet, side, "side_",
                                 render_every_frame=side.render_every_frame)
        side_filter = builder.AddNamedSystem("side_colour_filter", ColourFilterLocalizer(
            scenario.perception, side, believed_pose(camera_mount(side), side.calibration_error),
            sensor=Sensor.SIDE_CAMERA))
        builder.Connect(side_model.GetOutputPort("frame"), side_filter.GetInputPort("frame"))
        detection_ports.append((Sensor.SIDE_CAMERA, side_filter.GetOutputPort("detection")))
    if localizer != "none" and scenario.perception.radar:
        X_PR = radar_pose_in_paper(scenario.radar.position_m, scenario.radar.pitch_deg)
        radar = builder.AddNamedSystem("radar", RadarModel(
            scenario.radar, X_WP @ X_PR, piglet.index(),
            thrown.radar_snr_offset_db))
        _connect_kinematics(builder, plant, radar)
        builder.Connect(figure.GetOutputPort("reflectors"), radar.GetInputPort("reflectors"))
        radar_filter = builder.AddNamedSystem("radar_filter", RadarFilter(
            scenario.radar, believed_pose(X_PR, scenario.radar.calibration_error)))
        builder.Connect(radar.GetOutputPort("radar_frame"),
                        radar_filter.GetInputPort("radar_frame"))
        detection_ports.append((Sensor.RADAR, radar_filter.GetOutputPort("detection")))
    track = None
    if detection_ports:
        track = builder.AddNamedSystem("track", TrackCollector(
            [sensor for sensor, _ in detection_ports], scenario.perception))
        for sensor, port in detection_ports:
            builder.Connect(port, track.GetInputPort(f"{sensor.value}_detection"))

    # The predictor publishes the interception point.
    name = scenario.predictor.name
    if name == "oracle":
        predictor = builder.AddNamedSystem("oracle_predictor", OraclePredictor(
            scenario.predictor, piglet.index(), k_drag))
        _connect_kinematics(builder, plant, predictor)
        builder.Connect(piglet_contact.get_output_port(),
                        predictor.GetInputPort("piglet_contact"))
    else:
        if track is None:
            raise ScenarioError(f"predictor.name = {name!r} needs a localiser; "
                                "perception.localizer = 'none' gives it no track")
        factory = {"ballistic": lambda: make_ballistic_predictor(scenario.predictor),
                   "ekf": lambda: make_ekf_predictor(scenario.predictor, k_drag, PublishPolicy(
                       scenario.predictor.ekf, travel_time_model(scenario.controller),
                       tuple(scenario.robot.home_xy_m),
                       scenario.predictor.latency.bounds_s()[1])),
                   "cnn": lambda: make_cnn_predictor(scenario.predictor)}[name]
        predictor = builder.AddNamedSystem(f"{name}_predictor", factory())
        builder.Connect(track.GetOutputPort("track"), predictor.GetInputPort("track"))

    # The paper's velocity controller (or the agent's goal or velocity), Drake's diff
    # IK, and the joint controller.
    goal_port = predictor.GetOutputPort("intercept")
    controller_type = VelocityController
    if agent is not None and agent.action == "goal":
        agent_goal = builder.AddNamedSystem("agent_goal", AgentGoal())
        builder.ExportInput(agent_goal.GetInputPort("action"), "action")
        goal_port = agent_goal.GetOutputPort("intercept")
    elif agent is not None:
        controller_type = AgentVelocityController
    controller = builder.AddNamedSystem("velocity_controller", controller_type(
        scenario.controller, basket.index(), X_BC, home_xy, R_WC_home))
    builder.Connect(goal_port, controller.GetInputPort("intercept"))
    if controller_type is AgentVelocityController:
        builder.ExportInput(controller.GetInputPort("action"), "action")
    builder.Connect(plant.get_body_poses_output_port(), controller.GetInputPort("body_poses"))
    diff_ik = builder.AddNamedSystem("differential_ik", DifferentialIkCommander(
        robot_plant, BASKET_CENTER_FRAME, scenario.diff_ik, q_home, scenario.controller.rate_hz))
    builder.Connect(controller.GetOutputPort("V_WC_desired"), diff_ik.GetInputPort("V_WC_desired"))
    wn, zeta = scenario.joint_control.natural_frequency_rad_s, scenario.joint_control.damping_ratio
    n = robot_plant.num_positions()
    joint_controller = builder.AddNamedSystem("joint_controller", InverseDynamicsController(
        robot_plant, kp=np.full(n, wn * wn), ki=np.zeros(n), kd=np.full(n, 2 * zeta * wn),
        has_reference_acceleration=scenario.joint_control.feedforward_acceleration))
    if scenario.joint_control.feedforward_acceleration:
        builder.Connect(diff_ik.GetOutputPort("desired_acceleration"),
                        joint_controller.get_input_port_desired_acceleration())
    effort = np.array([plant.get_joint_actuator(i).effort_limit()
                       for i in plant.GetJointActuatorIndices(robot.panda)])
    torque_limit = builder.AddNamedSystem("torque_limits", Saturation(-effort, effort))
    builder.Connect(plant.get_state_output_port(robot.panda),
                    joint_controller.get_input_port_estimated_state())
    builder.Connect(diff_ik.GetOutputPort("desired_state"),
                    joint_controller.get_input_port_desired_state())
    builder.Connect(joint_controller.get_output_port_control(), torque_limit.get_input_port())
    builder.Connect(torque_limit.get_output_port(), plant.get_actuation_input_port(robot.panda))

    # The catch judge.
    judge = builder.AddNamedSystem("catch_judge", CatchJudge(
        scenario.judge, piglet.index(), basket.index(), X_BC,
        robot_plant.GetVelocityUpperLimits(), scenario.simulation.time_step_s, k_drag,
        EndEffectorWrenchEstimator(robot_plant, BASKET_CENTER_FRAME)))
    builder.Connect(plant.get_body_poses_output_port(), judge.GetInputPort("body_poses"))
    builder.Connect(plant.get_body_spatial_velocities_output_port(),
                    judge.GetInputPort("body_spatial_velocities"))
    builder.Connect(plant.get_state_output_port(robot.panda), judge.GetInputPort("panda_state"))
    builder.Connect(goal_port, judge.GetInputPort("intercept"))
    builder.Connect(piglet_contact.get_output_port(), judge.GetInputPort("piglet_contact"))
    contact_torque = plant.get_generalized_contact_forces_output_port(robot.panda)
    if scenario.robot.basket_mount.kind == "sprung":
        # The arm feels the rail's spring and damper, not the contact itself.
        reaction = builder.AddNamedSystem("mount_reaction_torque", MountReactionTorque(
            plant, robot.panda, robot.basket))
        builder.Connect(contact_torque, reaction.GetInputPort("contact_torque"))
        builder.Connect(plant.get_state_output_port(), reaction.GetInputPort("plant_state"))
        builder.Connect(plant.get_generalized_acceleration_output_port(robot.basket),
                        reaction.GetInputPort("mount_acceleration"))
        contact_torque = reaction.GetOutputPort("external_torque")
        rebound = builder.AddNamedSystem("rail_rebound_damper", RailReboundDamper(
            plant, robot.basket, scenario.robot.basket_mount))
        builder.Connect(plant.get_state_output_port(), rebound.GetInputPort("plant_state"))
        builder.Connect(rebound.GetOutputPort("generalized_force"),
                        plant.get_applied_generalized_force_input_port())
    builder.Connect(contact_torque, judge.GetInputPort("panda_external_torque"))

    if agent is not None:
        observation = builder.AddNamedSystem("agent_observation", AgentObservation(
            agent.observation, piglet.index(), basket.index(), X_BC, agent.track_length,
            agent.image_size_hw))
        if agent.observation == "track":
            if track is None:
                raise ScenarioError("a track observation needs a localiser; "
                                    "perception.localizer = 'none' gives no track")
            builder.Connect(track.GetOutputPort("track"), observation.GetInputPort("track"))
        elif agent.observation == "state":
            _connect_kinematics(builder, plant, observation)
        else:
            if camera_model is None:
                raise ScenarioError("an image observation needs the camera; "
                                    "perception.localizer = 'none' renders no frames")
            builder.Connect(camera_model.GetOutputPort("frame"),
                            observation.GetInputPort("frame"))
        builder.ExportOutput(observation.GetOutputPort("observation"), "observation")

    # Playback.
    visualizer = None
    if meshcat is not None:
        meshcat.Delete()
        visualizer = MeshcatVisualizer.AddToBuilder(
            builder, scene_graph, meshcat,
            MeshcatVisualizerParams(publish_period=1.0 / scenario.playback.frames_per_second,
                                    role=Role.kIllustration))
        markers = builder.AddNamedSystem("playback_markers", PlaybackMarkers(
            meshcat, piglet.index(), scenario.playback.trace_hz))
        builder.Connect(plant.get_body_poses_output_port(), markers.GetInputPort("body_poses"))
        builder.Connect(predictor.GetOutputPort("intercept"), markers.GetInputPort("intercept"))
        set_up_scene(meshcat, home_xy)

    diagram = builder.Build()
    diagram.set_name("catching_cell")
    return CatchCell(scenario=scenario, diagram=diagram, plant=plant, judge=judge,
                     predictor=predictor, controller=controller, q_home=q_home,
                     drag_constant_per_m=k_drag, figure=figure, track=track,
                     camera_model=camera_model, meshcat=meshcat, visualizer=visualizer,
                     render_scene=render)
