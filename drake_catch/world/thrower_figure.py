"""ThrowerFigure: the person at the release point, in geometry only, for the sensors.

An underarm lob: the straight throwing arm (shoulder to hand, 0.62 m) swings about an
axis through the shoulder, so that at release (t = 0) the hand is at Piglet's release
point moving with its launch velocity. It then decelerates through a follow-through
(0.12 s) and pulls back to hang at the side (0.5 s), receding from the robot. The
figure has illustration and perception roles only: the camera sees skin tones and a
shirt, the radar sees a moving then receding arm; nothing collides with it.

The throw's release state is an abstract parameter of the context, set per throw.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.geometry import (
    Box,
    Capsule,
    FramePoseVector,
    GeometryFrame,
    GeometryInstance,
    IllustrationProperties,
    PerceptionProperties,
    RenderLabel,
    Rgba,
    SceneGraph,
    Sphere,
)
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import LeafSystem

from drake_catch.frames import X_WP, paper_to_world_vector

ARM_LENGTH_M = 0.62
FOLLOW_THROUGH_S = 0.12
PULL_BACK_S = 0.5
SKIN = Rgba(0.90, 0.66, 0.60, 1.0)
SHIRT = Rgba(0.22, 0.33, 0.58, 1.0)
TROUSERS = Rgba(0.28, 0.28, 0.31, 1.0)
# Render label of every part of the figure (MultibodyPlant labels bodies by index).
THROWER_LABEL = RenderLabel(30000)


@dataclass(frozen=True)
class ReleaseState:
    """Where and how fast the hand lets go, in the paper frame."""

    position_m: tuple[float, float, float] = (0.0, 0.0, 6.3)
    velocity_m_s: tuple[float, float, float] = (0.0, 6.0, -7.0)


@dataclass(frozen=True)
class Reflector:
    """A point of the figure as the radar sees it: world position, velocity, strength."""

    position_W: np.ndarray
    velocity_W: np.ndarray
    rcs_db: float


@functools.lru_cache(maxsize=16)
def _swing(release: ReleaseState) -> tuple:
    """What the swing of one throw keeps constant: shoulder, axis, arm at release, rates."""
    p = np.asarray(release.position_m, dtype=float)
    v = np.asarray(release.velocity_m_s, dtype=float)
    speed = float(np.linalg.norm(v))
    u = v / speed
    up = np.array([0.0, 1.0, 0.0])
    down_perp = -(up - (up @ u) * u)
    d0 = down_perp / np.linalg.norm(down_perp)  # arm direction at release: down, forward
    shoulder = p - ARM_LENGTH_M * d0
    axis = np.cross(d0, u)
    axis /= np.linalg.norm(axis)
    omega0 = speed / ARM_LENGTH_M
    follow_angle = 0.5 * omega0 * FOLLOW_THROUGH_S
    # Hanging straight down, as an angle about the same axis from d0.
    hang = -up - (-up @ axis) * axis
    hang /= np.linalg.norm(hang)
    rest_angle = math.atan2(np.cross(d0, hang) @ axis, d0 @ hang)
    for array in (shoulder, axis, d0):
        array.setflags(write=False)
    return shoulder, axis, d0, omega0, follow_angle, rest_angle


def arm_kinematics(release: ReleaseState, t: float):
    """Shoulder position, rotation axis, arm direction and angular rate at time t (paper)."""
    shoulder, axis, d0, omega0, follow_angle, rest_angle = _swing(release)
    if t <= FOLLOW_THROUGH_S:
        angle = omega0 * t - 0.5 * omega0 / FOLLOW_THROUGH_S * t * t
        rate = omega0 * (1 - t / FOLLOW_THROUGH_S)
    elif t <= FOLLOW_THROUGH_S + PULL_BACK_S:
        tau = (t - FOLLOW_THROUGH_S) / PULL_BACK_S
        angle = follow_angle + (rest_angle - follow_angle) * 0.5 * (1 - math.cos(math.pi * tau))
        rate = (rest_angle - follow_angle) * 0.5 * math.pi * math.sin(math.pi * tau) / PULL_BACK_S
    else:
        angle, rate = rest_angle, 0.0
    return shoulder, axis, _rotation(axis, angle) @ d0, rate


SWING_END_S = FOLLOW_THROUGH_S + PULL_BACK_S


def _frame_poses(release: ReleaseState, t: float) -> tuple[RigidTransform, RigidTransform]:
    """World poses of the body frame (at the shoulder) and the arm frame (z along the arm)."""
    shoulder_P, _, direction_P, _ = arm_kinematics(release, t)
    shoulder_W = X_WP @ shoulder_P
    direction_W = paper_to_world_vector(direction_P)
    z = direction_W / np.linalg.norm(direction_W)
    return (RigidTransform(shoulder_W),
            RigidTransform(RotationMatrix.MakeFromOneVector(z, 2), shoulder_W))


@functools.lru_cache(maxsize=16)
def _resting_frame_poses(release: ReleaseState) -> tuple[RigidTransform, RigidTransform]:
    """The poses at any time after the swing (arm_kinematics' last branch)."""
    return _frame_poses(release, math.inf)


def _rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rodrigues' rotation matrix."""
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


@dataclass(frozen=True)
class _Registration:
    """The figure's source and frames in one SceneGraph."""

    source_id: object
    body_frame: object
    arm_frame: object


class ThrowerFigure(LeafSystem):
    """Poses of the figure's body and arm frames for SceneGraph; its radar reflectors."""

    def __init__(self, scene_graph: SceneGraph, render_scene_graph: SceneGraph | None = None):
        """Registers the figure in `scene_graph`, and in `render_scene_graph` if given.

        With a render SceneGraph (world.render_scene), the perception geometry goes
        there instead, posed by the `render_geometry_pose` output.
        """
        super().__init__()
        self._release = self.DeclareAbstractParameter(AbstractValue.Make(ReleaseState()))
        self._main = self._register(scene_graph, illustration=True,
                                    perception=render_scene_graph is None)
        self.DeclareAbstractOutputPort(
            "geometry_pose", lambda: AbstractValue.Make(FramePoseVector()),
            lambda context, output: self._calc_poses(context, output, self._main))
        self.DeclareAbstractOutputPort(
            "reflectors", lambda: AbstractValue.Make([]), self._calc_reflectors)
        self._render = None
        if render_scene_graph is not None:
            self._render = self._register(render_scene_graph, illustration=False,
                                          perception=True)
            self.DeclareAbstractOutputPort(
                "render_geometry_pose", lambda: AbstractValue.Make(FramePoseVector()),
                lambda context, output: self._calc_poses(context, output, self._render))

    @property
    def source_id(self):
        return self._main.source_id

    @property
    def render_source_id(self):
        """The source in the render SceneGraph, or None without one."""
        return None if self._render is None else self._render.source_id

    def set_release(self, context, release: ReleaseState) -> None:
        context.get_mutable_abstract_parameter(int(self._release)).set_value(release)

    @staticmethod
    def _register(scene_graph: SceneGraph, illustration: bool,
                  perception: bool) -> _Registration:
        """The figure's source, frames and geometry (with the given roles) in one graph."""
        source = scene_graph.RegisterSource("thrower")
        registration = _Registration(
            source, scene_graph.RegisterFrame(source, GeometryFrame("thrower_body")),
            scene_graph.RegisterFrame(source, GeometryFrame("thrower_arm")))
        # Body geometry in the body frame B: origin at the shoulder, axes as world's,
        # for a person with shoulders 1.50 m above the floor.
        shoulder_height = 1.50
        legs_m = shoulder_height - 0.57
        B, A = registration.body_frame, registration.arm_frame
        parts = [
            (B, "torso", Box(0.25, 0.40, 0.62), RigidTransform([0.0, -0.2, -0.26]), SHIRT),
            (B, "head", Sphere(0.11), RigidTransform([0.0, -0.2, 0.2]), SKIN),
            (B, "legs", Box(0.22, 0.34, legs_m),
             RigidTransform([0.0, -0.2, -0.57 - legs_m / 2]), TROUSERS),
            # Arm geometry in the arm frame A: origin at the shoulder, z along the arm.
            (A, "upper_arm", Capsule(0.05, 0.28), RigidTransform([0, 0, 0.16]), SHIRT),
            (A, "forearm", Capsule(0.04, 0.26), RigidTransform([0, 0, 0.43]), SKIN),
            (A, "hand", Sphere(0.05), RigidTransform([0, 0, ARM_LENGTH_M]), SKIN),
        ]
        for frame, name, shape, X, colour in parts:
            instance = GeometryInstance(X, shape, f"thrower_{name}")
            if illustration:
                properties = IllustrationProperties()
                properties.AddProperty("phong", "diffuse", colour)
                instance.set_illustration_properties(properties)
            if perception:
                properties = PerceptionProperties()
                properties.AddProperty("phong", "diffuse", colour)
                properties.AddProperty("label", "id", THROWER_LABEL)
                instance.set_perception_properties(properties)
            scene_graph.RegisterGeometry(source, frame, instance)
        return registration

    def _state(self, context):
        release = context.get_abstract_parameter(int(self._release)).get_value()
        return arm_kinematics(release, context.get_time())

    def _calc_poses(self, context, output, registration: _Registration) -> None:
        release = context.get_abstract_parameter(int(self._release)).get_value()
        t = context.get_time()
        # After the pull-back the figure stands still: its poses are computed once.
        X_WB, X_WA = (_resting_frame_poses(release) if t > SWING_END_S
                      else _frame_poses(release, t))
        poses = FramePoseVector()
        poses.set_value(registration.body_frame, X_WB)
        poses.set_value(registration.arm_frame, X_WA)
        output.set_value(poses)

    def _calc_reflectors(self, context, output) -> None:
        shoulder_P, axis_P, direction_P, rate = self._state(context)
        reflectors = [Reflector(X_WP @ (shoulder_P + np.array([-0.2, -0.26, 0.0])),
                                np.zeros(3), 10.0)]  # torso, static
        for distance, rcs in ((0.3, 0.0), (ARM_LENGTH_M, 3.0)):  # elbow, hand
            p_P = shoulder_P + distance * direction_P
            v_P = rate * np.cross(axis_P, distance * direction_P)
            reflectors.append(Reflector(X_WP @ p_P, paper_to_world_vector(v_P), rcs))
        output.set_value(reflectors)
