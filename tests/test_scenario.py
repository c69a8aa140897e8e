"""Scenario loading and validation."""

import pytest

from drake_catch.scenario import Scenario, ScenarioError, dump_scenario, load_scenario


def test_defaults_are_the_paper_set_up():
    s = load_scenario(yaml_text="")
    assert s == Scenario()
    assert s.throw.distances_m == [5.12, 6.70]
    assert s.controller.rate_hz == 1000.0 and s.controller.max_speed_m_s == 1.7
    assert s.robot.basket_tilt_deg == 35.0


def test_yaml_overrides_and_round_trip(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text("seed: 7\nthrow:\n  distances_m: [4.0]\n"
                    "predictor:\n  latency:\n    preset: fixed\n    fixed_s: 0.15\n")
    s = load_scenario(path)
    assert (s.seed, s.throw.distances_m, s.predictor.latency.fixed_s) == (7, [4.0], 0.15)
    assert s.throw.release_y_m == Scenario().throw.release_y_m  # untouched default
    again = tmp_path / "again.yaml"
    again.write_text(dump_scenario(s))
    assert load_scenario(again) == s


@pytest.mark.parametrize("text, fragment", [
    ("bogus: 1\n", "unknown key 'bogus'"),
    ("throw:\n  bogus: 1\n", "unknown key 'throw.bogus'"),
    ("seed: 1.5\n", "seed = 1.5, expected a whole number"),
    ("throw:\n  release_y_m: abc\n", "throw.release_y_m = 'abc', expected a number"),
    ("throw:\n  distances_m: 3\n", "throw.distances_m = 3, expected a list"),
    ("throw: 5\n", "throw must be a mapping"),
    ("throw:\n  distances_m: [-2]\n", "throw.distances_m = -2.0, expected a distance"),
    ("throw:\n  distances_m: [100]\n", "expected a distance from 1.5 to 7.0 m"),
    ("predictor:\n  name: magic\n", "predictor.name = 'magic', expected one of oracle"),
    ("predictor:\n  latency:\n    preset: slow\n", "predictor.latency.preset = 'slow'"),
    ("controller:\n  max_speed_m_s: 3\n", "at most Franka's Cartesian limit"),
    ("controller:\n  approach: bangbang\n", "controller.approach = 'bangbang', expected one of"),
    ("controller:\n  braking_deceleration_m_s2: 20.0\n",
     "controller.braking_deceleration_m_s2 = 20.0, expected at most"),
    ("controller:\n  braking_gain_per_s: -1.0\n", "controller.braking_gain_per_s = -1.0"),
    ("robot:\n  posture: lazy\n", "robot.posture = 'lazy', expected one of centred, agile"),
    ("diff_ik:\n  follow_nearest_feasible: 2\n", "expected true or false"),
    ("simulation:\n  time_step_s: 0.01\n", "simulation.time_step_s"),
    ("a: [\n", "not valid YAML"),
    ("camera:\n  fps: 120\n  exposure_s: 0.01\n",
     "exposures shorter than the frame period 1/camera.fps = 0.008333 s"),
    ("camera:\n  depth_exposure_s: -0.001\n", "camera.exposure_s/depth_exposure_s"),
    ("camera:\n  rolling_shutter_readout_s: 0.05\n",
     "camera.rolling_shutter_readout_s/colour_depth_offset_s = [0.05, 0.0], expected a "
     "readout from 0 to the frame period"),
    ("camera:\n  colour_depth_offset_s: -0.04\n",
     "camera.rolling_shutter_readout_s/colour_depth_offset_s"),
    ("predictor:\n  ballistic_curve: cubic\n",
     "predictor.ballistic_curve = 'cubic', expected one of time, depth"),
    ("judge:\n  collision_behavior:\n    upper_torque_thresholds: [35, 35, 32, 30, 29, 27, -24]\n",
     "judge.collision_behavior.upper_torque_thresholds = [35.0, 35.0, 32.0, 30.0, 29.0, 27.0, "
     "-24.0], expected 7 finite positive numbers"),
    ("judge:\n  collision_behavior:\n    upper_force_thresholds: [40, 40, .nan, 35, 35, 35]\n",
     "judge.collision_behavior.upper_force_thresholds = [40.0, 40.0, nan, 35.0, 35.0, 35.0], "
     "expected 6 finite positive numbers"),
    ("judge:\n  collision_behavior:\n    lower_torque_thresholds: [25, 25]\n",
     "lower_torque_thresholds = [25.0, 25.0], expected 7 finite positive numbers"),
    ("judge:\n  collision_behavior:\n    lower_torque_thresholds: [36, 25, 22, 20, 19, 17, 14]\n",
     "upper_torque_thresholds = [35.0, 35.0, 32.0, 30.0, 29.0, 27.0, 24.0], expected each at "
     "least its lower_torque_thresholds value"),
    ("controller:\n  cushion:\n    distance_m: 0.8\n",
     "controller.cushion.distance_m = 0.8, expected a travel in (0, 0.6] m"),
    ("controller:\n  cushion:\n    acceleration_m_s2: 20.0\n",
     "controller.cushion.acceleration_m_s2 = 20.0, expected a positive number at most "
     "controller.max_acceleration_m_s2 (13.0)"),
    ("robot:\n  basket_mount:\n    kind: springy\n",
     "robot.basket_mount.kind = 'springy', expected one of rigid, sprung"),
    ("robot:\n  basket_mount:\n    stiffness_n_per_m: -100.0\n",
     "robot.basket_mount.stiffness_n_per_m = -100.0, expected a positive number"),
    ("robot:\n  basket_mount:\n    lateral_damping_n_s_per_m: .nan\n",
     "robot.basket_mount.lateral_damping_n_s_per_m = nan, expected a number >= 0"),
    ("robot:\n  basket_mount:\n    preload_n: 2.0\n",
     "robot.basket_mount.preload_n = 2.0, expected at least 4.56 N"),
    ("robot:\n  basket_mount:\n    rebound_damping_n_s_per_m: 4.0\n",
     "robot.basket_mount.rebound_damping_n_s_per_m = 4.0, expected at least "
     "robot.basket_mount.damping_n_s_per_m (8.0)"),
    ("judge:\n  timeout_s: 3e0\n",
     "judge.timeout_s = '3e0', expected a number (YAML reads 3e0 as text: write it with a "
     "dot and a signed exponent, such as 1.0e+9)"),
])
def test_bad_scenarios_name_the_key(tmp_path, text, fragment):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(ScenarioError) as error:
        load_scenario(path)
    message = str(error.value)
    assert fragment in message
    assert str(path) in message
    assert "\n" not in message


def test_missing_file():
    with pytest.raises(ScenarioError, match="no such scenario file"):
        load_scenario("/nonexistent/scenario.yaml")


def test_a_stored_scenario_text_is_parsed_once_and_each_caller_gets_its_own_copy():
    from drake_catch.scenario import dump_scenario, scenario_from_text
    from drake_catch.scenario.loading import _parsed

    text = dump_scenario(Scenario.for_object("foam_ball"))
    _parsed.cache_clear()
    first, second = scenario_from_text(text), scenario_from_text(text)
    assert _parsed.cache_info().misses == 1 and _parsed.cache_info().hits == 1
    assert first == second == load_scenario(yaml_text=text)
    first.predictor.name = "ekf"
    assert second.predictor.name == "oracle" and scenario_from_text(text).predictor.name == "oracle"
