"""DrakeCatch-v0: Gymnasium's own checker, exact reset, the actions' effect, the reward."""

import json

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import drake_catch.gym  # noqa: F401  (registers DrakeCatch-v0)
from drake_catch.scenario import Scenario
from tests.simulation import without_robot_safety

# A tuning-block throw that colour + EKF catches in the closed loop (0.6.0), whose
# crossing (about X -0.05, Y 0.43 m) is 13 cm from home (0, 0.3).
CAUGHT_SEED = 1000


def _episode(env, seed, policy):
    observation, info = env.reset(seed=seed)
    rewards, observations = [], [observation]
    while True:
        observation, reward, terminated, truncated, info = env.step(policy(observation, info))
        rewards.append(reward)
        observations.append(observation)
        if terminated or truncated:
            return rewards, observations, info


@pytest.mark.parametrize("observation, action", [
    ("track", "goal"), ("state", "velocity"), ("image", "goal")])
def test_gymnasium_check_env_passes(observation, action):
    env = gymnasium.make("DrakeCatch-v0", observation=observation, action=action,
                         render_mode="rgb_array")
    check_env(env.unwrapped, skip_render_check=False)
    observation_value, _ = env.reset(seed=3)
    assert env.observation_space.contains(observation_value)


def test_the_module_prefixed_id_imports_the_package_itself():
    env = gymnasium.make("drake_catch.gym:DrakeCatch-v0", observation="state")
    assert type(env.unwrapped).__name__ == "DrakeCatchEnv"


@pytest.mark.slow
def test_reset_with_a_seed_reproduces_the_throw_exactly():
    env = gymnasium.make("DrakeCatch-v0", observation="state", action="velocity")
    actions = [np.array([0.4 * np.sin(i / 5), 0.2]) for i in range(40)]

    def run(seed):
        observation, _ = env.reset(seed=seed)
        out = [observation]
        for a in actions:
            out.append(env.step(a)[0])
        return np.array(out)

    first, again, other = run(7), run(7), run(8)
    assert np.array_equal(first, again)
    assert not np.allclose(first[:, :6], other[:, :6])  # another throw


@pytest.mark.slow
def test_following_the_ekf_catches_where_staying_home_misses():
    scenario = without_robot_safety(Scenario())
    scenario.predictor.name = "ekf"
    env = gymnasium.make("DrakeCatch-v0", observation="track", action="goal",
                         scenario=scenario)
    home = np.array([0.0, 0.3])

    def follow_ekf(_, info):
        estimate = info["predictor_estimate"]
        return np.asarray(estimate) if estimate is not None else home

    rewards, _, info = _episode(env, CAUGHT_SEED, follow_ekf)
    assert info["outcome"] == "caught" and info["throw_seed"] == CAUGHT_SEED
    assert sum(rewards) == 1.0 and rewards[-1] == 1.0
    rewards, _, info = _episode(env, CAUGHT_SEED, lambda *_: home)
    assert info["outcome"] != "caught" and sum(rewards) == 0.0


def test_a_velocity_action_moves_the_basket_within_frankas_speed_limit():
    env = gymnasium.make("DrakeCatch-v0", observation="state", action="velocity")
    observation, _ = env.reset(seed=4)
    start = observation[6:9].copy()
    speeds = []
    for _ in range(25):  # 0.25 s asking for more than the limit along +X
        observation = env.step(np.array([1.7, 0.0]))[0]
        speeds.append(np.linalg.norm(observation[9:12]))
    moved = observation[6:9] - start
    assert moved[0] > 0.05 and abs(moved[1]) < 0.02 and abs(moved[2]) < 0.02
    assert max(speeds) <= 1.7 * 1.05


def test_the_shaped_reward_is_minus_the_distance_to_the_crossing_per_second():
    env = gymnasium.make("DrakeCatch-v0", observation="state", action="goal",
                         shaped_reward_weight=2.0)
    env.reset(seed=CAUGHT_SEED)
    reward = env.step(np.array([0.0, 0.3]))[1]
    # The basket is at home, 13-14 cm from the crossing: -2 * 0.135 m * 0.01 s.
    assert -2 * 0.15 * 0.01 < reward < -2 * 0.12 * 0.01


@pytest.mark.parametrize("kwargs, message", [
    ({"observation": "pixels"}, "observation='pixels', expected one of track, state, image"),
    ({"action": "torque"}, "action='torque', expected one of goal, velocity"),
    ({"shaped_reward_weight": -1.0}, "shaped_reward_weight=-1.0"),
    ({"render_mode": "ansi"}, "render_mode='ansi', expected None or 'rgb_array'"),
])
def test_bad_arguments_name_the_argument(kwargs, message):
    # (gymnasium.make turns render_mode "human" into a wrapper over "rgb_array".)
    with pytest.raises(ValueError, match=message):
        gymnasium.make("DrakeCatch-v0", **kwargs)


@pytest.mark.slow
def test_the_example_script_plays_a_throw(tmp_path):
    import subprocess
    import sys
    from pathlib import Path
    example = Path(__file__).resolve().parents[1] / "examples" / "gym_follow_the_ekf.py"
    scenario = tmp_path / "no_safety.yaml"
    scenario.write_text("predictor: {name: ekf}\njudge: {robot_safety: false}\n")
    result = subprocess.run([sys.executable, str(example), "--throws", "1", "--scenario",
                             str(scenario)], capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    assert "seed 1000: caught" in result.stdout


def test_reset_with_a_seed_throws_what_simulate_with_that_seed_throws():
    from tests.cli_runner import run_main

    env = gymnasium.make("DrakeCatch-v0", observation="state", action="velocity")
    observation, info = env.reset(seed=7)
    result = run_main("simulate", "--seed", "7", "--json")
    assert result.returncode == 0, result.stderr
    throw = json.loads(result.stdout)["throws"][0]
    assert info["throw_seed"] == throw["seed"] == 7
    # Piglet's state at the reset is the release of simulate's throw (paper frame).
    np.testing.assert_allclose(observation[:3], throw["release_position_m"], atol=1e-9)
    velocity = observation[3:6]
    assert np.linalg.norm(velocity) == pytest.approx(throw["release_speed_m_s"], rel=1e-9)
    elevation_deg = np.degrees(np.arctan2(velocity[1], np.hypot(velocity[0], velocity[2])))
    assert elevation_deg == pytest.approx(throw["release_angle_deg"], abs=1e-6)


def test_a_velocity_action_is_rate_limited_at_13_m_s2_like_every_command():
    # A step from rest to Franka's 1.7 m/s along X: the controller's commanded basket
    # velocity grows by 13 m/s^2 x 1 ms per tick, so it takes 0.131 s to get there.
    env = gymnasium.make("DrakeCatch-v0", observation="state", action="velocity")
    env.reset(seed=4)
    controller = env.unwrapped.cell.diagram.GetSubsystemByName("velocity_controller")
    context = controller.GetMyContextFromRoot(env.unwrapped.simulator.get_context())
    start_s = context.get_time()
    for _ in range(20):
        env.step(np.array([1.7, 0.0]))
        commanded = np.array(controller.GetOutputPort("V_WC_desired").Eval(context))[3:]
        elapsed_s = context.get_time() - start_s
        speed = np.linalg.norm(commanded)
        assert speed <= min(13.0 * (elapsed_s + 0.0011), 1.7) + 1e-4, (elapsed_s, speed)
        assert speed >= min(13.0 * (elapsed_s - 0.0011), 1.7) - 1e-3, (elapsed_s, speed)
    assert speed == pytest.approx(1.7, abs=1e-3)
