"""How an outside agent (a Gymnasium policy) acts on the cell and observes it.

Its action takes the place of the predictor's goal or of the velocity law; its
observation is one output port. Used by build_cell when `agent` is given
(drake_catch.gym builds its environment on it).

Actions, in the paper frame: `goal`, a point (X, Y) on the interception plane, which the
paper's velocity controller drives the basket to (clamped to its window around home);
`velocity`, the basket's velocity (vX, vY) on the plane, clipped to Franka's 1.7 m/s and
rate-limited at 13 m/s^2 like every command, the depth held on the plane.

Observations: `track`, the last N detections as the paper's predictor sees them (capture
time relative to now [s], X, Y, Z [m], sensor: 1 camera, 2 radar, 3 side camera; zeros
before the first); `state`, ground truth (Piglet's position and velocity, the basket's
position and velocity, paper frame); `image`, the camera's latest colour frame resized
to the observation size (uint8).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity
from pydrake.systems.framework import BasicVector, DiagramBuilder, LeafSystem

from drake_catch.contracts import CameraFrame, InterceptEstimate, NoFrame, Sensor, Track
from drake_catch.control.velocity_controller import VelocityController, clip_norm
from drake_catch.frames import (
    INTERCEPTION_PLANE_Z_M,
    world_to_paper_point,
    world_to_paper_vector,
)
from drake_catch.scenario import ScenarioError
from drake_catch.world.cell_world import CellWorld

ACTIONS = ("goal", "velocity")
OBSERVATIONS = ("track", "state", "image")
SENSOR_CODES = {Sensor.CAMERA: 1.0, Sensor.RADAR: 2.0, Sensor.SIDE_CAMERA: 3.0}
TRACK_COLUMNS = 5
STATE_SIZE = 12


@dataclass(frozen=True)
class AgentConfig:
    """What the agent does (action) and sees (observation)."""

    action: str = "goal"
    observation: str = "track"
    track_length: int = 32  # detections in a `track` observation
    image_size_hw: tuple[int, int] = (120, 160)  # an `image` observation's size


class AgentGoal(LeafSystem):
    """Input `action` (goal X, Y on the plane [m]); output `intercept`, that goal now."""

    def __init__(self):
        super().__init__()
        self._action = self.DeclareVectorInputPort("action", 2)
        self.DeclareAbstractOutputPort(
            "intercept", lambda: AbstractValue.Make(InterceptEstimate(
                "agent", 0.0, 0.0, (0.0, 0.0), math.inf)), self._calc_intercept)

    def _calc_intercept(self, context, output) -> None:
        goal = self._action.Eval(context)
        now = context.get_time()
        output.set_value(InterceptEstimate("agent", now, now, (float(goal[0]), float(goal[1])),
                                           math.inf))


class AgentVelocityController(VelocityController):
    """The velocity controller with the agent's (vX, vY) in place of the paper's law.

    Input `action` [m/s], clipped in norm to max_speed_m_s; the depth error is driven to
    the plane by the paper's gain; the base class adds the orientation hold and the
    acceleration limit.
    """

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._action = self.DeclareVectorInputPort("action", 2)

    def plane_velocity(self, context, p_P: np.ndarray) -> np.ndarray:
        action = np.asarray(self._action.Eval(context), dtype=float)
        if not np.all(np.isfinite(action)):
            action = np.zeros(2)
        v = clip_norm(action, self._config.max_speed_m_s)
        depth = self._config.gain_per_s * (INTERCEPTION_PLANE_Z_M - p_P[2])
        return np.array([v[0], v[1], depth])


class AgentObservation(LeafSystem):
    """Output `observation`: the chosen observation of the cell at the current time."""

    def __init__(self, kind: str, piglet_body_index, basket_body_index, X_BC: RigidTransform,
                 track_length: int = 32, image_size_hw: tuple[int, int] = (120, 160)):
        super().__init__()
        if kind not in OBSERVATIONS:
            raise ValueError(f"observation {kind!r}, expected one of {', '.join(OBSERVATIONS)}")
        self.kind = kind
        self._piglet = int(piglet_body_index)
        self._basket = int(basket_body_index)
        self._X_BC = X_BC
        self._length = track_length
        self._size_hw = image_size_hw
        if kind == "track":
            self._track = self.DeclareAbstractInputPort("track", AbstractValue.Make(Track()))
            self.DeclareVectorOutputPort("observation", track_length * TRACK_COLUMNS,
                                         self._calc_track)
        elif kind == "state":
            self._poses = self.DeclareAbstractInputPort(
                "body_poses", AbstractValue.Make([RigidTransform()]))
            self._velocities = self.DeclareAbstractInputPort(
                "body_spatial_velocities", AbstractValue.Make([SpatialVelocity.Zero()]))
            self.DeclareVectorOutputPort("observation", STATE_SIZE, self._calc_state)
        else:
            self._frame = self.DeclareAbstractInputPort("frame", AbstractValue.Make(NoFrame()))
            height, width = image_size_hw
            self._blank = np.zeros((height, width, 3), np.uint8)
            self.DeclareAbstractOutputPort(
                "observation", lambda: AbstractValue.Make(self._blank.copy()),
                self._calc_image)

    def _calc_track(self, context, output: BasicVector) -> None:
        detections = self._track.Eval(context).detections[-self._length:]
        now = context.get_time()
        rows = np.zeros((self._length, TRACK_COLUMNS))
        for row, d in zip(rows[self._length - len(detections):], detections):
            row[:] = (d.capture_time_s - now, *d.position_m, SENSOR_CODES[d.sensor])
        output.SetFromVector(rows.ravel())

    def _calc_state(self, context, output: BasicVector) -> None:
        poses = self._poses.Eval(context)
        velocities = self._velocities.Eval(context)
        X_WC = poses[self._basket] @ self._X_BC
        V_basket = velocities[self._basket].Shift(
            poses[self._basket].rotation() @ self._X_BC.translation())
        output.SetFromVector(np.concatenate([
            world_to_paper_point(poses[self._piglet].translation()),
            world_to_paper_vector(velocities[self._piglet].translational()),
            world_to_paper_point(X_WC.translation()),
            world_to_paper_vector(V_basket.translational())]))

    def _calc_image(self, context, output) -> None:
        frame = self._frame.Eval(context)
        if not isinstance(frame, CameraFrame):
            output.set_value(self._blank.copy())
            return
        height, width = self._size_hw
        output.set_value(cv2.resize(frame.colour, (width, height),
                                    interpolation=cv2.INTER_AREA))


def add_agent_observation(builder: DiagramBuilder, world: CellWorld, track, camera_frame,
                          agent: AgentConfig) -> None:
    """The cell's agent step: the exported output `observation` the agent sees."""
    observation = builder.AddNamedSystem("agent_observation", AgentObservation(
        agent.observation, world.thrown.index(), world.basket.index(), world.X_BC,
        agent.track_length, agent.image_size_hw))
    if agent.observation == "track":
        if track is None:
            raise ScenarioError("a track observation needs a localiser; "
                                "perception.localizer = 'none' gives no track")
        builder.Connect(track.GetOutputPort("track"), observation.GetInputPort("track"))
    elif agent.observation == "state":
        world.connect_kinematics(builder, observation)
    else:
        if camera_frame is None:
            raise ScenarioError("an image observation needs the camera; "
                                "perception.localizer = 'none' renders no frames")
        builder.Connect(camera_frame, observation.GetInputPort("frame"))
    builder.ExportOutput(observation.GetOutputPort("observation"), "observation")
