"""The sprung basket: its mass split, its lumped design, and what the arm feels through it."""

import numpy as np
import pytest
from pydrake.multibody.plant import MultibodyPlant
from scipy.integrate import solve_ivp

from drake_catch.cell import build_cell
from drake_catch.control.home_pose import make_robot_plant
from drake_catch.frames import GRAVITY_M_S2
from drake_catch.robot_safety import EndEffectorWrenchEstimator
from drake_catch.scenario import SPRUNG_MOVING_MASS_KG, BasketMountConfig, Scenario
from drake_catch.world.models import add_robot
from drake_catch.world.plush_contact import PlushContactModel, combined_pair
from tests.simulation import simulate_seed, without_robot_safety

FLANGE_STROKE_M = 0.08  # drake_catch/world/model_files.py
BASKET_SDF_CONTACT = (20000.0, 0.0)  # the cup's own stiffness and dissipation


def sprung_scenario() -> Scenario:
    scenario = Scenario()
    scenario.robot.basket_mount.kind = "sprung"
    return scenario


def test_the_sprung_basket_weighs_what_the_rigid_one_does():
    masses = {}
    for kind in ("rigid", "sprung"):
        plant = MultibodyPlant(0.0)
        robot = add_robot(plant, BasketMountConfig(kind=kind))
        plant.Finalize()
        masses[kind] = {plant.get_body(i).name(): plant.get_body(i).default_mass()
                        for i in plant.GetBodyIndices(robot.basket)}
    assert sum(masses["sprung"].values()) == pytest.approx(sum(masses["rigid"].values()))
    moving = masses["sprung"]["basket_carriage"] + masses["sprung"]["basket_cup"]
    assert moving == pytest.approx(SPRUNG_MOVING_MASS_KG)


def lumped_catch(mount: BasketMountConfig, speed_m_s: float):
    """Piglet on the cup on the rail, along the axis: (peak force on the arm, stroke).

    Piglet's pair contact (Hunt-Crossley, plush_contact) drives the moving mass against
    the preloaded spring, the damper (compression side) and the stop at 0.
    """
    plush = PlushContactModel()
    k, d = combined_pair(plush.stiffness_n_m, 1.399, *BASKET_SDF_CONTACT)
    m_toy, m_cup = plush.mass_kg, SPRUNG_MOVING_MASS_KG

    def rail_force(x, v):
        return mount.preload_n + mount.stiffness_n_per_m * x + mount.damping_n_s_per_m * v

    def flow(_, y):
        x_toy, v_toy, x_cup, v_cup = y
        squeeze = x_toy - x_cup
        contact = max(k * squeeze * (1 + d * (v_toy - v_cup)), 0.0) if squeeze > 0 else 0.0
        a_cup = (contact - rail_force(x_cup, v_cup)) / m_cup
        if x_cup <= 0 and a_cup < 0:  # held at the stop
            a_cup = 0.0
        return [v_toy, -contact / m_toy, v_cup, a_cup]

    y = solve_ivp(flow, (0, 0.3), [0, speed_m_s, 0, 0], max_step=2e-5).y
    moving = y[2] > 0
    return float(rail_force(y[2][moving], y[3][moving]).max()), float(y[2].max())


def test_the_lumped_sprung_catch_stays_under_the_force_threshold_within_the_stroke():
    mount = BasketMountConfig(kind="sprung")
    force, stroke = lumped_catch(mount, 7.0)
    assert force < 30.0 and stroke < FLANGE_STROKE_M
    rigid_force, _ = lumped_catch(BasketMountConfig(kind="sprung", stiffness_n_per_m=1e6,
                                                   damping_n_s_per_m=2000.0), 7.0)
    assert rigid_force > 150.0  # a cup that cannot give way meets the whole impact


@pytest.fixture(scope="module")
def sprung_cell():
    return build_cell(without_robot_safety(sprung_scenario()))


@pytest.mark.slow
def test_the_arm_feels_the_rails_spring_and_damper(sprung_cell):
    """Franka's wrench estimate along the cup axis equals preload + k x + c x' while the
    carriage moves on its rail, less the moving mass's weight that its model already
    expects at the flange (lateral springs add under a newton here)."""
    cell, mount = sprung_cell, sprung_cell.scenario.robot.basket_mount
    plant = cell.plant
    robot_plant, _ = make_robot_plant()
    estimator = EndEffectorWrenchEstimator(robot_plant, "basket_center")
    panda = plant.GetModelInstanceByName("panda")
    rail = plant.GetJointByName("basket_mount")
    pairs = []

    def compare(root):
        context = plant.GetMyContextFromRoot(root)
        x, v = rail.get_translation(context), rail.get_translation_rate(context)
        # Moving inward, past the first centimetre (where the carriage accelerates at
        # ~100 m/s^2 and the step's implicit damping sees the step's end speed).
        if x < 0.01 or v < 0.1:
            return
        judge_context = cell.judge.GetMyContextFromRoot(root)
        torque = cell.judge.GetInputPort("panda_external_torque").Eval(judge_context)
        q = plant.GetPositions(context, panda)
        force = estimator.wrench(q, torque)[:3]
        axis = plant.GetFrameByName("basket_center").CalcPoseInWorld(context).rotation().col(2)
        weight_inward = SPRUNG_MOVING_MASS_KG * GRAVITY_M_S2 * axis[2]
        pairs.append((float(-force @ axis),
                      mount.preload_n + mount.stiffness_n_per_m * x + mount.damping_n_s_per_m * v
                      - weight_inward))

    simulate_seed(cell, 1000, observer=compare)
    assert len(pairs) > 20
    felt, law = np.array(pairs).T
    assert np.all(np.abs(felt - law) < 1.0 + 0.05 * law), np.abs(felt - law).max()
