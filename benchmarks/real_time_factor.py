"""Real-time factor of one throw: simulated seconds per wall-clock second.

    python benchmarks/real_time_factor.py [--throws N] [--control-rate-hz R]

Measures the default scenario (oracle at 1 kHz, 1 ms plant step), without and with
the Meshcat recording, over the same seeded throws. With --control-rate-hz, also without
recording with the controller, diff IK and the oracle at that rate instead of 1 kHz (the
plant and the judge stay at 1 ms): what the 1 kHz Python systems and the diff-IK QP cost,
and how the same throws end. Prints the numbers; asserts none.
"""

import argparse
import statistics
import time

from pydrake.geometry import Meshcat

from drake_catch.cell import build_cell
from drake_catch.scenario import Scenario


def measure(cell, throws: int, record: bool) -> tuple[list[float], list]:
    """Each throw's real-time factor, and its ThrowOutcome."""
    factors, outcomes = [], []
    for seed in range(throws):
        throw = cell.sample_throw((5.12, 6.70)[seed % 2], seed)
        start = time.perf_counter()
        outcome = cell.simulate(throw, record=record).outcome
        wall = time.perf_counter() - start
        factors.append(outcome.decided_time_s / wall)
        outcomes.append(outcome)
    return factors, outcomes


def at_control_rate(rate_hz: float) -> Scenario:
    """The default scenario with the controller, diff IK and the oracle at rate_hz."""
    scenario = Scenario()
    scenario.controller.rate_hz = rate_hz
    scenario.predictor.rate_hz = rate_hz
    return scenario


def summary(factors: list[float], outcomes: list) -> str:
    caught = sum(outcome.caught for outcome in outcomes)
    miss_cm = 100 * statistics.mean(outcome.miss_distance_m for outcome in outcomes)
    return (f"median {statistics.median(factors):.2f} (min {min(factors):.2f}, max "
            f"{max(factors):.2f}); caught {caught}/{len(outcomes)}, mean miss {miss_cm:.2f} cm")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--throws", type=int, default=4)
    parser.add_argument("--control-rate-hz", type=float, default=None,
                        help="also measure with the controller, diff IK and oracle at this rate")
    args = parser.parse_args()
    start = time.perf_counter()
    plain = build_cell(Scenario())
    build_s = time.perf_counter() - start
    recorded = build_cell(Scenario(), meshcat=Meshcat())
    without, outcomes = measure(plain, args.throws, record=False)
    with_recording, _ = measure(recorded, args.throws, record=True)
    print(f"build_cell: {build_s:.2f} s")
    print(f"real-time factor without recording: median {statistics.median(without):.2f} "
          f"(min {min(without):.2f}, max {max(without):.2f}) over {args.throws} throws")
    print(f"real-time factor with recording:    median {statistics.median(with_recording):.2f} "
          f"(min {min(with_recording):.2f}, max {max(with_recording):.2f})")
    if args.control_rate_hz is not None:
        factors, slower = measure(build_cell(at_control_rate(args.control_rate_hz)),
                                  args.throws, record=False)
        print(f"control at 1000 Hz: {summary(without, outcomes)}")
        print(f"control at {args.control_rate_hz:g} Hz: {summary(factors, slower)}")


if __name__ == "__main__":
    main()
