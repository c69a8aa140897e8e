"""Other thrown objects: their model files against their published properties, the
scenario's object presets, and each object seen by the colour filter and the radar."""

import colorsys
import math
from pathlib import Path

import numpy as np
import pytest
from pydrake.multibody.plant import MultibodyPlant

from drake_catch.cell import build_cell
from drake_catch.experiments.overrides import set_parameter
from drake_catch.scenario import Scenario, ScenarioError, load_scenario, validate_scenario
from drake_catch.scenario.objects import OBJECTS
from drake_catch.world.aerodynamics import drag_constant_per_m
from drake_catch.world.models import add_thrown_object
from tests.simulation import throw_for_seed, without_robot_safety

# (mass [kg], radius [m]) from their sources: ITF Appendix I (56.0-59.4 g, 6.54-6.86 cm);
# a 7 cm, 35 kg/m^3 foam sphere.
PUBLISHED = {"tennis_ball": ((0.0560, 0.0594), (0.0327, 0.0343)),
             "foam_ball": ((0.0050, 0.0080), (0.0345, 0.0355))}
SCENE_COLOURS = {"skin": (0.90, 0.66, 0.60), "shirt": (0.22, 0.33, 0.58),
                 "trousers": (0.28, 0.28, 0.31), "floor": (0.42, 0.43, 0.45),
                 "foam pad": (0.55, 0.56, 0.6)}  # models/basket_padded.sdf


def _model(name):
    plant = MultibodyPlant(0.0)
    instance = add_thrown_object(plant, name)
    plant.Finalize()
    body = plant.GetBodyByName(name, instance)
    return plant, body


@pytest.mark.parametrize("name", sorted(PUBLISHED))
def test_each_model_file_has_its_published_mass_and_size(name):
    plant, body = _model(name)
    (m_low, m_high), (r_low, r_high) = PUBLISHED[name]
    assert m_low <= body.default_mass() <= m_high
    inspector_radius = math.sqrt(OBJECTS[name].reference_area_m2 / math.pi)
    assert r_low <= inspector_radius <= r_high
    # The surface offset is 0.71 r: the median depth of a sphere's visible pixels.
    assert OBJECTS[name].camera_surface_offset_m == pytest.approx(0.71 * inspector_radius)


def _hsv_cv(rgb):
    h, s, v = colorsys.rgb_to_hsv(*rgb)
    return np.array([h * 180, s * 255, v * 255])


def _inside(hsv, obj):
    return all(lo <= x <= hi for x, lo, hi in zip(hsv, obj.hsv_lower, obj.hsv_upper))


OBJECT_COLOURS = {"piglet": (0.96, 0.42, 0.68), "tennis_ball": (0.78, 0.90, 0.16),
                  "foam_ball": (0.20, 0.72, 0.30), "bottle": (0.55, 0.25, 0.80)}


@pytest.mark.parametrize("name", sorted(OBJECT_COLOURS))
def test_each_colour_range_holds_its_object_and_nothing_else_in_the_scene(name):
    assert _inside(_hsv_cv(OBJECT_COLOURS[name]), OBJECTS[name])
    others = {**SCENE_COLOURS, **{n: c for n, c in OBJECT_COLOURS.items() if n != name}}
    for other, colour in others.items():
        assert not _inside(_hsv_cv(colour), OBJECTS[name]), other


def test_the_tennis_balls_drag_constant_from_its_numbers():
    scenario = Scenario.for_object("tennis_ball")
    _, body = _model("tennis_ball")
    k = drag_constant_per_m(scenario.aerodynamics, body.default_mass())
    assert k == pytest.approx(0.5 * 1.2 * 0.55 * math.pi * 0.0335**2 / 0.057, rel=1e-9)


def test_radar_echoes_follow_the_materials():
    # Normal-incidence Fresnel reflectance R = ((n - 1) / (n + 1))^2, n = sqrt(eps), times
    # the projected area; rubber (eps 3) is a far better reflector than plush or foam.
    def r(eps):
        n = math.sqrt(eps)
        return ((n - 1) / (n + 1)) ** 2
    tennis = 10 * math.log10(r(3.0) * math.pi * 0.0335**2 / (r(1.2) * 0.015))
    assert OBJECTS["tennis_ball"].radar_snr_offset_db == pytest.approx(tennis)
    assert OBJECTS["foam_ball"].radar_snr_offset_db < -15 < 5 < tennis


def test_a_scenario_file_that_throws_another_object_takes_its_properties():
    s = load_scenario(yaml_text="throw:\n  object: tennis_ball\naerodynamics:\n"
                                "  drag_coefficient: 0.6\n")
    assert s.throw.object == "tennis_ball"
    assert s.aerodynamics.drag_coefficient == 0.6  # the file's own value wins
    assert s.aerodynamics.reference_area_m2 == OBJECTS["tennis_ball"].reference_area_m2
    assert tuple(s.perception.hsv_lower) == OBJECTS["tennis_ball"].hsv_lower
    swept = set_parameter(Scenario(), "throw.object", "foam_ball")
    assert swept.predictor.ekf.camera_surface_offset_m == pytest.approx(0.71 * 0.035)


@pytest.mark.parametrize("yaml_text, message", [
    ("throw:\n  object: frisbee\n", "throw.object = .frisbee., expected one of piglet"),
    ("throw:\n  object: [1]\n", "throw.object"),
])
def test_bad_objects_are_scenario_errors(yaml_text, message):
    with pytest.raises(ScenarioError, match=message):
        load_scenario(yaml_text=yaml_text)


def test_another_object_with_piglets_properties_is_refused():
    scenario = Scenario()
    scenario.throw.object = "foam_ball"
    with pytest.raises(ScenarioError, match="still Piglet's; build it with Scenario.for_object"):
        validate_scenario(scenario)


@pytest.mark.parametrize("name, outcome", [("tennis_ball", "left_basket"),
                                           ("foam_ball", "caught")])
@pytest.mark.slow
def test_the_colour_filter_tracks_each_object_and_the_oracle_reaches_it(name, outcome):
    """The oracle puts the basket under each; the tennis ball, which rebounds at 0.75
    (ITF), bounces out of the rigid cup, the foam ball stays."""
    scenario = without_robot_safety(Scenario.for_object(name))
    scenario.predictor.name = "ekf"
    cell = build_cell(scenario)
    result = cell.simulate(throw_for_seed(cell, 1001))
    assert result.perception.detections_camera >= 10
    assert result.perception.final_intercept_error_m < 0.1
    oracle = without_robot_safety(Scenario.for_object(name))
    oracle_cell = build_cell(oracle)
    result = oracle_cell.simulate(throw_for_seed(oracle_cell, 1001)).outcome
    assert result.miss_distance_m < 0.03 and result.outcome == outcome


PADDED_BASKET = Path(__file__).resolve().parents[1] / "examples/scenarios/padded_basket.yaml"


@pytest.mark.slow
def test_the_padded_cup_keeps_the_tennis_ball_the_bare_cup_returns():
    """Seed 1001 again (the bare cup returned it, above), in padded_basket.yaml's cup and
    with Franka's safety layer on: the pad keeps it and the arm's reflex never fires."""
    scenario = Scenario.for_object("tennis_ball")
    scenario.robot.basket_mount = load_scenario(PADDED_BASKET).robot.basket_mount
    cell = build_cell(scenario)
    result = cell.simulate(throw_for_seed(cell, 1001)).outcome
    assert result.outcome == "caught" and result.safety_violation is None
    assert max(result.peak_external_wrench[:3]) < 40.0  # the ROS 2 driver's reflex force


# One strip 10 cm long and 6 cm wide, 2 cm above the centre of mass, and one 10 cm long
# and 2 cm wide, 8 cm below it: numbers simple enough to do by hand.
STRIPS = ((-0.13, -0.03, 0.01), (0.02, 0.12, 0.03))
RHO, CROSS, AXIAL = 1.2, 0.9, 0.8


def test_strip_drag_across_the_axis_has_the_moment_of_its_centre_of_pressure():
    from drake_catch.world.strip_drag import strip_drag_W
    v = np.array([5.0, 0.0, 0.0])  # across the body's z axis, no spin
    force, moment = strip_drag_W(np.eye(3), v, np.zeros(3), STRIPS, CROSS, AXIAL, RHO)
    q = 0.5 * RHO * 25.0 * CROSS
    areas, heights = (0.1 * 0.02, 0.1 * 0.06), (-0.08, 0.07)
    assert np.allclose(force, [-q * sum(areas), 0.0, 0.0])
    # Each strip's force -q A x at height z: moment (0, 0, z) x (-q A, 0, 0) = (0, -q A z, 0).
    assert np.allclose(moment, [0.0, -q * sum(a * z for a, z in zip(areas, heights)), 0.0])


def test_strip_drag_along_the_axis_meets_the_widest_section_without_moment():
    from drake_catch.world.strip_drag import strip_drag_W
    force, moment = strip_drag_W(np.eye(3), np.array([0.0, 0.0, -4.0]), np.zeros(3),
                                 STRIPS, CROSS, AXIAL, RHO)
    assert np.allclose(force, [0.0, 0.0, 0.5 * RHO * AXIAL * math.pi * 0.03**2 * 16.0])
    assert np.allclose(moment, 0.0)


def test_strip_drag_damps_a_spin_about_a_transverse_axis():
    from drake_catch.world.strip_drag import strip_drag_W
    w = np.array([0.0, 8.0, 0.0])
    _, moment = strip_drag_W(np.eye(3), np.zeros(3), w, STRIPS, CROSS, AXIAL, RHO)
    assert moment[1] < 0 and abs(moment[0]) < 1e-12 and abs(moment[2]) < 1e-12
    # Tilted 90 degrees the same spin is about the body's own axis: no cross-flow.
    R = np.array([[1.0, 0, 0], [0, 0, -1.0], [0, 1.0, 0]])  # body z along world -y
    _, moment = strip_drag_W(R, np.zeros(3), w, STRIPS, CROSS, AXIAL, RHO)
    assert np.allclose(moment, 0.0)


@pytest.mark.slow
def test_the_bottle_tumbles_off_its_aim_and_the_oracle_still_catches_it():
    scenario = without_robot_safety(Scenario.for_object("bottle"))
    cell = build_cell(scenario)
    throw = throw_for_seed(cell, 1000)
    result = cell.simulate(throw)
    assert result.outcome.caught
    # Its point-mass aim does not hold for a body whose drag follows its attitude.
    assert math.dist(result.outcome.crossing_xy_m, throw.aim_xy_m) > 0.05


@pytest.mark.slow
def test_the_example_script_throws_every_object():
    import subprocess
    import sys
    from pathlib import Path
    example = Path(__file__).resolve().parents[1] / "examples" / "throw_other_objects.py"
    # --padded: the padded cup's path; the bare cup's is the scenario's default.
    result = subprocess.run([sys.executable, str(example), "--seed", "1001", "--padded"],
                            capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    lines = result.stdout.strip().splitlines()
    assert [line.split(":")[0].strip() for line in lines] == list(OBJECTS)
