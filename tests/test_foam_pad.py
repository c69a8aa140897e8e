"""The padded cup's memory-foam pad: its stated model, its model files, and Drake's drops."""

import math
import re

import pytest
from scipy.integrate import quad

from drake_catch.assets import MODELS_DIR
from drake_catch.control.home_pose import make_robot_plant
from drake_catch.scenario import ScenarioError, load_scenario
from drake_catch.world.foam_pad import FoamPadModel
from drake_catch.world.models import BASKET_CENTER_FRAME, BASKET_SDFS
from drake_catch.world.plush_contact import combined_pair, hunt_crossley_impact
from tests.contact_drops import collision_contact, drop_onto_basket

PAD = FoamPadModel()
PADDED_SDF = BASKET_SDFS["rigid", True]
TENNIS_BALL_MASS_KG = 0.057
TENNIS_BALL_SDF = MODELS_DIR / "tennis_ball.sdf"


def test_the_pads_spring_stores_the_winkler_beds_energy_at_full_compression():
    # The Winkler bed integrated over the sphere's footprint, F(x) = pi K R x^2.
    winkler = PAD.modulus_pa / PAD.thickness_m
    energy, _ = quad(lambda x: math.pi * winkler * PAD.reference_radius_m * x**2,
                     0.0, PAD.thickness_m)
    assert PAD.stiffness_n_m * PAD.thickness_m**2 / 2 == pytest.approx(energy, rel=1e-9)
    # 12 lbf over ASTM D3574's 323 cm^2 foot at 25 %: 6.6 kPa; (2/3) pi E R: 464 N/m.
    assert PAD.modulus_pa == pytest.approx(6610, rel=1e-3)
    assert PAD.stiffness_n_m == pytest.approx(464, rel=1e-2)


def test_the_pad_rebounds_test_hs_steel_ball_to_a_fifth_of_its_drop():
    drop = hunt_crossley_impact(PAD.stiffness_n_m, PAD.dissipation_s_m, PAD.test_ball_mass_kg,
                                math.sqrt(2 * 9.81 * 0.5))
    assert drop.restitution ** 2 * 0.5 == pytest.approx(0.10, abs=1e-4)  # 10 of 50 cm


@pytest.mark.parametrize("mass_kg, stiffness_scale", [(0.057, 1.0), (0.15, 3.0), (0.0167, 0.2)])
def test_hunt_crossley_restitution_depends_only_on_dissipation_times_speed(mass_kg,
                                                                           stiffness_scale):
    """Why test H fixes d for every object: without gravity, m x'' = -k x (1 + d x')
    scales to one equation in d v."""
    reference = hunt_crossley_impact(PAD.stiffness_n_m, PAD.dissipation_s_m,
                                     PAD.test_ball_mass_kg, 3.0, gravity_m_s2=0.0)
    other = hunt_crossley_impact(stiffness_scale * PAD.stiffness_n_m, PAD.dissipation_s_m,
                                 mass_kg, 3.0, gravity_m_s2=0.0)
    assert other.restitution == pytest.approx(reference.restitution, abs=1e-6)


@pytest.mark.parametrize("kind", ["rigid", "sprung"])
def test_both_padded_cups_carry_the_models_pad(kind):
    path = BASKET_SDFS[kind, True]
    assert collision_contact(path, "pad_collision") == (
        pytest.approx(PAD.stiffness_n_m, rel=1e-5), pytest.approx(PAD.dissipation_s_m, rel=1e-5))
    pad_link = path.read_text().split('name="basket_pad"')[1]
    assert re.search(r"<mass>([\d.]+)</mass>", pad_link).group(1) == f"{PAD.mass_kg:.6g}"


def test_the_pad_moves_the_basket_centre_out_by_its_thickness():
    centres = {}
    for pad in ("none", "memory_foam"):
        plant, _ = make_robot_plant(pad)
        frame = plant.GetFrameByName(BASKET_CENTER_FRAME)
        X = frame.CalcPoseInBodyFrame(plant.CreateDefaultContext())
        centres[pad] = X.translation()
    offset = centres["memory_foam"] - centres["none"]
    assert offset == pytest.approx([PAD.thickness_m, 0.0, 0.0], abs=1e-9)


@pytest.mark.parametrize("speed_m_s", [3.0, 6.0])
def test_a_tennis_ball_dropped_onto_the_pad_rebounds_as_the_model_says(speed_m_s):
    rebound, compression = drop_onto_basket(speed_m_s, "tennis_ball", PADDED_SDF)
    k, d = combined_pair(PAD.stiffness_n_m, PAD.dissipation_s_m,
                         *collision_contact(TENNIS_BALL_SDF, "ball_collision"))
    model = hunt_crossley_impact(k, d, TENNIS_BALL_MASS_KG, speed_m_s)
    assert rebound == pytest.approx(model.restitution, abs=0.03)
    assert compression == pytest.approx(model.max_compression_m, rel=0.1)
    assert compression < PAD.thickness_m  # it does not reach the shell
    bare, _ = drop_onto_basket(speed_m_s, "tennis_ball")
    assert rebound < 0.7 * bare  # measured: 0.42 against 0.62 at 3 m/s


def test_a_bad_pad_or_a_preload_too_weak_for_the_pads_mass_gets_a_one_line_error():
    with pytest.raises(ScenarioError, match="robot.basket_mount.pad = 'foam', expected one of "
                                            "none, memory_foam"):
        load_scenario(yaml_text="robot:\n  basket_mount:\n    pad: foam\n")
    with pytest.raises(ScenarioError, match=r"robot.basket_mount.preload_n = 5.0, expected at "
                                            r"least 6.11 N \(the 0.268 kg"):
        load_scenario(yaml_text="robot:\n  basket_mount:\n    pad: memory_foam\n")
    load_scenario(yaml_text="robot:\n  basket_mount:\n    kind: rigid\n    pad: memory_foam\n")
