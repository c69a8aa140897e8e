"""The sprung basket (ours): the cup gives way on springs and dampers instead of the arm.

A rigid cup stops a 0.15 kg toy at 5-7 m/s over the toy's own few centimetres, with
150-250 N that the arm meets at once: four to six times Franka's 40 N reflex threshold.
Sprung, the cup's carriage slides along the cup's axis on an 8 cm rail, pressed against
a stop by a preloaded spring (so that it stays put while the arm accelerates) and
braked by a damper; across the axis the cup floats on the carriage on a softer spring
and a damper, for the toy's hits on the wall. The arm then feels the springs and
dampers, not the contact. These are design values, ours, sized with the lumped model
in tests/test_basket_mount.py, not a product's datasheet.

`MountReactionTorque` turns the plant's contact forces into what Franka's joint torque
sensors would report with such a cup: Franka's model knows the cup as rigid at its
rest, so the arm also feels the mount's own accelerations, M[arm, mount] * v'_mount.
"""

from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import (
    FixedOffsetFrame,
    LinearBushingRollPitchYaw,
    ModelInstanceIndex,
    PlanarJoint,
    PrismaticSpring,
)
from pydrake.systems.framework import BasicVector, LeafSystem

from drake_catch.scenario import BasketMountConfig

RAIL_JOINT = "basket_mount"
FLOAT_JOINT = "basket_float"
# The cup may turn about its own axis (it is round); a weak spring keeps it from
# wandering [N m/rad], a damper [N m s/rad].
_SPIN_STIFFNESS = 0.05
_SPIN_DAMPING = 0.005


def add_sprung_mount(plant: MultibodyPlant, basket: ModelInstanceIndex,
                     config: BasketMountConfig) -> None:
    """The rail's spring and damper, and the cup's floating joint on the carriage."""
    rail = plant.GetJointByName(RAIL_JOINT, basket)
    rail.set_default_damping(config.damping_n_s_per_m)
    # The spring's free length lies preload / k beyond the stop, so at the stop it
    # pushes the carriage outward with the preload.
    plant.AddForceElement(PrismaticSpring(
        rail, -config.preload_n / config.stiffness_n_per_m, config.stiffness_n_per_m))
    # Planar joint frames: z along the cup's axis (the links' x), through the centre of
    # the opening's basket_center frame moved down the axis to the links' origin plane
    # (the links' frames coincide at rest).
    p_BC = plant.GetFrameByName("basket_center", basket).GetFixedPoseInBodyFrame().translation()
    X_axis = RigidTransform(RotationMatrix.MakeYRotation(np.pi / 2), [0.0, p_BC[1], p_BC[2]])
    carriage = plant.GetBodyByName("basket_carriage", basket)
    cup = plant.GetBodyByName("basket_cup", basket)
    on_carriage = plant.AddFrame(FixedOffsetFrame("cup_seat", carriage.body_frame(), X_axis))
    on_cup = plant.AddFrame(FixedOffsetFrame("cup_axis", cup.body_frame(), X_axis))
    c = config.lateral_damping_n_s_per_m
    plant.AddJoint(PlanarJoint(FLOAT_JOINT, on_carriage, on_cup, damping=[c, c, _SPIN_DAMPING]))
    k = config.lateral_stiffness_n_per_m
    plant.AddForceElement(LinearBushingRollPitchYaw(
        on_carriage, on_cup, torque_stiffness_constants=[0.0, 0.0, _SPIN_STIFFNESS],
        torque_damping_constants=[0.0, 0.0, 0.0], force_stiffness_constants=[k, k, 0.0],
        force_damping_constants=[0.0, 0.0, 0.0]))


class RailReboundDamper(LeafSystem):
    """The rail damper's rebound side, stiffer than its compression side.

    Like a shock absorber's, it damps the return more (config.rebound_damping_n_s_per_m
    against damping_n_s_per_m), so the carriage comes back to its stop slowly instead
    of striking it.

    In: `plant_state`. Out: `generalized_force`, the plant's applied generalized force
    (the extra rebound damping on the rail's coordinate, zero elsewhere).
    """

    def __init__(self, plant: MultibodyPlant, basket: ModelInstanceIndex,
                 config: BasketMountConfig):
        super().__init__()
        self._rail = plant.GetJointByName(RAIL_JOINT, basket).velocity_start()
        self._positions = plant.num_positions()
        self._extra = config.rebound_damping_n_s_per_m - config.damping_n_s_per_m
        self._n = plant.num_velocities()
        self._state = self.DeclareVectorInputPort(
            "plant_state", plant.num_positions() + plant.num_velocities())
        self.DeclareVectorOutputPort("generalized_force", self._n, self._calc)

    def _calc(self, context, output: BasicVector) -> None:
        speed = float(self._state.Eval(context)[self._positions + self._rail])
        force = np.zeros(self._n)
        force[self._rail] = -self._extra * min(speed, 0.0)
        output.SetFromVector(force)


class MountReactionTorque(LeafSystem):
    """The arm's external joint torques with a sprung cup, as Franka's sensors see them.

    In: `contact_torque`, the contact forces' generalized forces on the arm (J^T F, as if
    the cup were rigid), `plant_state` (the whole plant) and `mount_acceleration` (the
    basket model's generalized accelerations). Out: `external_torque` = contact_torque -
    M[arm, mount] * v'_mount. Coriolis terms of the mount's own speeds (under 1 N at
    the catch's speeds) are left out.
    """

    def __init__(self, plant: MultibodyPlant, panda: ModelInstanceIndex,
                 basket: ModelInstanceIndex):
        super().__init__()
        self._plant = plant
        self._context = plant.CreateDefaultContext()
        self._arm = _velocity_indices(plant, panda)
        self._mount = _velocity_indices(plant, basket)
        self._contact = self.DeclareVectorInputPort("contact_torque", len(self._arm))
        self._state = self.DeclareVectorInputPort(
            "plant_state", plant.num_positions() + plant.num_velocities())
        self._acceleration = self.DeclareVectorInputPort("mount_acceleration", len(self._mount))
        self.DeclareVectorOutputPort("external_torque", len(self._arm), self._calc)

    def coupling(self, state: np.ndarray) -> np.ndarray:
        """M[arm, mount]: the arm's generalized forces per unit mount acceleration."""
        self._plant.SetPositionsAndVelocities(self._context, state)
        return self._plant.CalcMassMatrix(self._context)[np.ix_(self._arm, self._mount)]

    def _calc(self, context, output: BasicVector) -> None:
        acceleration = self._acceleration.Eval(context)
        output.SetFromVector(self._contact.Eval(context)
                             - self.coupling(self._state.Eval(context)) @ acceleration)


def _velocity_indices(plant: MultibodyPlant, instance: ModelInstanceIndex) -> np.ndarray:
    """The plant's velocity indices of a model instance's joints, in order."""
    indices = []
    for j in plant.GetJointIndices(instance):
        joint = plant.get_joint(j)
        indices += range(joint.velocity_start(), joint.velocity_start() + joint.num_velocities())
    return np.array(sorted(indices), dtype=int)
