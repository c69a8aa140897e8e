"""Train Stable-Baselines3's PPO in DrakeCatch-v0 (optional; not run by the tests).

    pip install stable-baselines3
    python examples/gym_train_ppo.py [--timesteps 20000] [--eval-throws 20]

Ground-truth state observation, goal action, the reward shaped by the basket's distance
to the crossing (weight 1). Trains on the CPU (about 40 environment steps per second
here, so 20000 steps take some 10 minutes), then plays held-out throws with the trained
policy (deterministic) and prints how many it caught.
"""

import argparse
import sys

import gymnasium
import numpy as np

import drake_catch.gym  # noqa: F401  (registers DrakeCatch-v0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--timesteps", type=int, default=20000)
    parser.add_argument("--eval-throws", type=int, default=20)
    args = parser.parse_args()
    try:
        from stable_baselines3 import PPO
    except ImportError:
        sys.exit("gym_train_ppo.py: needs Stable-Baselines3: pip install stable-baselines3")
    env = gymnasium.make("DrakeCatch-v0", observation="state", action="goal",
                         shaped_reward_weight=1.0)
    model = PPO("MlpPolicy", env, n_steps=256, batch_size=64, seed=0, verbose=0)
    model.learn(total_timesteps=args.timesteps)
    caught = 0
    for seed in range(100000, 100000 + args.eval_throws):  # held-out seeds
        observation, info = env.reset(seed=seed)
        while True:
            action, _ = model.predict(observation, deterministic=True)
            observation, _, terminated, truncated, info = env.step(np.asarray(action))
            if terminated or truncated:
                break
        caught += info["outcome"] == "caught"
    print(f"PPO after {args.timesteps} steps: caught {caught}/{args.eval_throws} held-out throws")


if __name__ == "__main__":
    main()
