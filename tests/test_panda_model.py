"""The Panda model against Franka's published DH table, limits and inertials."""


import numpy as np
import pytest
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import JacobianWrtVariable

from drake_catch.world.models import PANDA_JOINTS, PANDA_URDF, add_robot
from tests.panda_dh import (
    MASSES,
    Q_MAX,
    Q_MIN,
    REFLECTED_INERTIA,
    TAU_MAX,
    V_MAX,
    dh_forward_kinematics,
)


@pytest.fixture(scope="module")
def panda():
    plant = MultibodyPlant(0.0)
    Parser(plant).AddModels(str(PANDA_URDF))
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("panda_link0"))
    plant.Finalize()
    return plant


def test_frames_and_joints_follow_franka_names(panda):
    for i in range(9):
        assert panda.HasBodyNamed(f"panda_link{i}")
    for name in PANDA_JOINTS:
        assert panda.HasJointNamed(name)
    assert panda.num_positions() == 7 and panda.num_actuators() == 7


def test_forward_kinematics_matches_dh_table(panda):
    rng = np.random.default_rng(42)
    context = panda.CreateDefaultContext()
    link8 = panda.GetFrameByName("panda_link8")
    for _ in range(50):
        q = rng.uniform(Q_MIN, Q_MAX)
        panda.SetPositions(context, q)
        X = link8.CalcPoseInWorld(context).GetAsMatrix4()
        T = dh_forward_kinematics(q)
        assert np.linalg.norm(X[:3, 3] - T[:3, 3]) < 1e-3
        assert np.allclose(X[:3, :3], T[:3, :3], atol=1e-6)


def test_home_reach_of_zero_configuration(panda):
    # At q = 0 the flange sits 0.088 m forward and 0.333+0.316+0.384-0.107 m up.
    context = panda.CreateDefaultContext()
    p = panda.GetFrameByName("panda_link8").CalcPoseInWorld(context).translation()
    assert np.allclose(p, [0.088, 0, 0.333 + 0.316 + 0.384 - 0.107], atol=1e-9)


def test_joint_limits_as_published(panda):
    assert np.allclose(panda.GetPositionLowerLimits(), Q_MIN)
    assert np.allclose(panda.GetPositionUpperLimits(), Q_MAX)
    assert np.allclose(panda.GetVelocityUpperLimits(), V_MAX)
    assert np.allclose(panda.GetVelocityLowerLimits(), -np.array(V_MAX))
    efforts = [panda.get_joint_actuator(i).effort_limit()
               for i in panda.GetJointActuatorIndices()]
    assert np.allclose(efforts, TAU_MAX)


def test_link_masses_from_dynamic_identification(panda):
    masses = [panda.GetBodyByName(f"panda_link{i}").default_mass() for i in range(1, 8)]
    assert np.allclose(masses, MASSES)
    # Every identified inertia is physically valid (Drake checks on parse, too).
    context = panda.CreateDefaultContext()
    for i in range(1, 8):
        body = panda.GetBodyByName(f"panda_link{i}")
        assert body.CalcSpatialInertiaInBodyFrame(context).IsPhysicallyValid()


def test_each_drive_adds_its_reflected_inertia_to_its_joint(panda):
    context = panda.CreateDefaultContext()
    panda.SetPositions(context, [0.3, -0.5, 0.2, -2.0, 0.4, 1.8, 0.7])
    with_drives = panda.CalcMassMatrix(context)
    for i in panda.GetJointActuatorIndices():
        panda.get_joint_actuator(i).SetRotorInertia(context, 0.0)
    links_only = panda.CalcMassMatrix(context)
    assert np.allclose(with_drives - links_only, np.diag(REFLECTED_INERTIA), atol=1e-12)


def test_a_toys_whole_momentum_at_the_basket_spins_no_joint_past_its_limit():
    """The impulse p = m v of a 0.15 kg toy at 7 m/s, stopped at once at the basket
    centre, changes the joint speeds by M^-1 J^T p: with the drives' inertia no joint
    gets a quarter of its limit; the links alone would spin joint 6 past it."""
    plant = MultibodyPlant(0.0)
    add_robot(plant)
    plant.Finalize()
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, [0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.785])
    basket_center = plant.GetFrameByName("basket_center")
    J = plant.CalcJacobianTranslationalVelocity(
        context, JacobianWrtVariable.kV, basket_center, [0, 0, 0],
        plant.world_frame(), plant.world_frame())
    axis = basket_center.CalcPoseInWorld(context).rotation().matrix()[:, 2]
    impulse = 0.15 * 7.0 * -axis  # into the opening

    def speed_change_ratio():
        return np.abs(np.linalg.solve(plant.CalcMassMatrix(context), J.T @ impulse)) / V_MAX

    assert speed_change_ratio().max() < 0.25
    for i in plant.GetJointActuatorIndices():
        plant.get_joint_actuator(i).SetRotorInertia(context, 0.0)
    assert speed_change_ratio().max() > 1.0
