"""The sprung basket (ours): the cup slides on a rail along its axis, on a spring and a damper.

A rigid cup stops a 0.15 kg toy at 5-7 m/s over the toy's own few centimetres, with
150-250 N that the arm meets at once: five times Franka's 40 N reflex threshold. On a
rail the 0.2 kg cup gives way instead. A preloaded spring presses it against a stop
(so it does not rattle while the arm accelerates), a linear damper takes the energy,
and the arm feels only the spring and damper force, preload + k x + c xdot, over the
stroke (models/tools/make_models.py: 8 cm). These are design values, ours, sized by
the lumped model in tests/test_basket_mount.py, not a product's datasheet.

`MountReactionTorque` turns the plant's contact forces into what Franka's joint torque
sensors would report with such a cup: its model knows the cup as rigid at the stop, so
the cup's own acceleration along the rail, M_arm,rail * q''_rail, is felt too.
"""

from __future__ import annotations

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import ModelInstanceIndex, PrismaticSpring
from pydrake.systems.framework import BasicVector, LeafSystem

from drake_catch.scenario import BasketMountConfig

MOUNT_JOINT = "basket_mount"


def add_mount_spring(plant: MultibodyPlant, basket: ModelInstanceIndex,
                     config: BasketMountConfig) -> None:
    """The rail's damper and its preloaded spring (before Finalize)."""
    joint = plant.GetJointByName(MOUNT_JOINT, basket)
    joint.set_default_damping(config.damping_n_s_per_m)
    # The spring's free length lies preload / k beyond the stop, so at the stop it
    # pushes the cup outward with the preload.
    plant.AddForceElement(PrismaticSpring(
        joint, -config.preload_n / config.stiffness_n_per_m, config.stiffness_n_per_m))


class MountReactionTorque(LeafSystem):
    """The arm's external joint torques with a sprung cup, as Franka's sensors see them.

    In: `contact_torque`, the contact forces' generalized forces on the arm (J^T F, as if
    the cup were rigid), `plant_state` (the whole plant) and `rail_acceleration`. Out:
    `external_torque` = contact_torque - M[arm, rail] * q''_rail (Coriolis terms of the
    rail's speed, under 1 N at the catch's speeds, are left out).
    """

    def __init__(self, plant: MultibodyPlant, panda: ModelInstanceIndex,
                 basket: ModelInstanceIndex):
        super().__init__()
        self._plant = plant
        self._context = plant.CreateDefaultContext()
        joint = plant.GetJointByName(MOUNT_JOINT, basket)
        self._rail = joint.velocity_start()
        self._arm = np.array([plant.get_joint(j).velocity_start()
                              for j in plant.GetJointIndices(panda)
                              if plant.get_joint(j).num_velocities() == 1])
        self._contact = self.DeclareVectorInputPort("contact_torque", len(self._arm))
        self._state = self.DeclareVectorInputPort(
            "plant_state", plant.num_positions() + plant.num_velocities())
        self._acceleration = self.DeclareVectorInputPort("rail_acceleration", 1)
        self.DeclareVectorOutputPort("external_torque", len(self._arm), self._calc)

    def coupling(self, state: np.ndarray) -> np.ndarray:
        """M[arm, rail]: the arm's generalized force per unit rail acceleration."""
        self._plant.SetPositionsAndVelocities(self._context, state)
        return self._plant.CalcMassMatrix(self._context)[self._arm, self._rail]

    def _calc(self, context, output: BasicVector) -> None:
        rail = float(self._acceleration.Eval(context)[0])
        output.SetFromVector(self._contact.Eval(context)
                             - self.coupling(self._state.Eval(context)) * rail)
