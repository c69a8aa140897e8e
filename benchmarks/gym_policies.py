"""Two policies in DrakeCatch-v0, and the environment's step rate.

    python benchmarks/gym_policies.py [--throws 100] [--seed 100000]

A random policy (a goal drawn uniformly from the action space at every step, seeded)
and the "go to the EKF's estimate" policy (the goal is the scenario's EKF estimate from
`info`, home before the first) play the same throws (held-out seeds by default, the
track observation, 10 ms steps). Prints each policy's catch rate with its 95 % Wilson
interval, and the steps per second of this one process (the simulation, the camera's
rendering and the policy). Asserts nothing; run it on an otherwise idle machine.
"""

import argparse
import time

import gymnasium
import numpy as np

import drake_catch.gym  # noqa: F401  (registers DrakeCatch-v0)
from drake_catch.experiments.statistics import wilson_interval


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--throws", type=int, default=100)
    parser.add_argument("--seed", type=int, default=100000, help="first throw's seed")
    args = parser.parse_args()
    env = gymnasium.make("DrakeCatch-v0", observation="track", action="goal")
    space = env.action_space
    space.seed(0)
    home = np.asarray(env.unwrapped.cell.scenario.robot.home_xy_m, dtype=float)

    def follow_ekf(info):
        estimate = info["predictor_estimate"]
        return np.asarray(estimate) if estimate is not None else home

    policies = {"random goal": lambda info: space.sample(), "go to the EKF's estimate": follow_ekf}
    seeds = range(args.seed, args.seed + args.throws)
    print(f"{args.throws} throws, seeds {seeds[0]}-{seeds[-1]}, track observation, goal action")
    for name, policy in policies.items():
        caught, steps, seconds = 0, 0, 0.0
        for seed in seeds:
            _, info = env.reset(seed=seed)
            start = time.perf_counter()
            while True:
                _, reward, terminated, truncated, info = env.step(policy(info))
                steps += 1
                if terminated or truncated:
                    break
            seconds += time.perf_counter() - start
            caught += info["outcome"] == "caught"
        low, high = wilson_interval(caught, args.throws)
        print(f"{name:>26}: caught {caught}/{args.throws} ({100 * caught / args.throws:.0f} %, "
              f"95 % interval {100 * low:.0f}-{100 * high:.0f} %), "
              f"{steps / seconds:.0f} steps/s ({steps} steps of 10 ms)")


if __name__ == "__main__":
    main()
