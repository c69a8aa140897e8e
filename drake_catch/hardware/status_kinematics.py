"""The arm's body poses from the robot's status: what a catcher knows of a real Panda.

In the simulated cell the velocity controller reads the plant's body poses; a catcher
driving a real Panda has only drake-franka-driver's `lcmt_panda_status`. This system
computes the same poses by forward kinematics of the measured joint positions on the
controller's own model of the arm (`control.home_pose.make_robot_plant`, whose base sits
where the cell's does), so the controller runs unchanged on either. A status that is not
7 joints gives the home pose's, and says so on `status_ok`.
"""

from __future__ import annotations

import numpy as np
from drake import lcmt_panda_status
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import BodyIndex
from pydrake.systems.framework import LeafSystem


class StatusKinematics(LeafSystem):
    """`panda_status` in; `body_poses` of the arm model's bodies (world frame) out."""

    def __init__(self, robot_plant: MultibodyPlant, q_home: np.ndarray):
        super().__init__()
        self._plant = robot_plant
        # Scratch context for the kinematics only; the robot's state is the status.
        self._scratch = robot_plant.CreateDefaultContext()
        self._q_home = np.asarray(q_home, dtype=float)
        self._n = robot_plant.num_positions()
        self._status = self.DeclareAbstractInputPort(
            "panda_status", AbstractValue.Make(lcmt_panda_status()))
        self.DeclareAbstractOutputPort(
            "body_poses", lambda: AbstractValue.Make([RigidTransform()]), self._poses)
        self.DeclareAbstractOutputPort(
            "status_ok", lambda: AbstractValue.Make(False),
            lambda context, output: output.set_value(self._measured(context) is not None))

    def _measured(self, context) -> np.ndarray | None:
        status = self._status.Eval(context)
        q = np.asarray(status.joint_position, dtype=float)
        if status.num_joints != self._n or q.shape != (self._n,) or not np.all(np.isfinite(q)):
            return None
        return q

    def _poses(self, context, output) -> None:
        # Indexed by BodyIndex, as the plant's own body_poses output is.
        q = self._measured(context)
        self._plant.SetPositions(self._scratch, self._q_home if q is None else q)
        output.set_value([self._plant.EvalBodyPoseInWorld(self._scratch, self._plant.get_body(
            BodyIndex(i))) for i in range(self._plant.num_bodies())])
