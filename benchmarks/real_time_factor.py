"""Real-time factor of one throw: simulated seconds per wall-clock second.

    python benchmarks/real_time_factor.py [--throws N]

Measures the default scenario (oracle at 1 kHz, 1 ms plant step), without and with
the Meshcat recording, over the same seeded throws. Prints the numbers; asserts none.
"""

import argparse
import statistics
import time

from pydrake.geometry import Meshcat

from drake_catch.cell import build_cell
from drake_catch.scenario import Scenario


def measure(cell, throws: int, record: bool) -> list[float]:
    factors = []
    for seed in range(throws):
        throw = cell.sample_throw((5.12, 6.70)[seed % 2], seed)
        start = time.perf_counter()
        outcome = cell.simulate(throw, record=record).outcome
        wall = time.perf_counter() - start
        factors.append(outcome.decided_time_s / wall)
    return factors


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--throws", type=int, default=4)
    args = parser.parse_args()
    start = time.perf_counter()
    plain = build_cell(Scenario())
    build_s = time.perf_counter() - start
    recorded = build_cell(Scenario(), meshcat=Meshcat())
    without = measure(plain, args.throws, record=False)
    with_recording = measure(recorded, args.throws, record=True)
    print(f"build_cell: {build_s:.2f} s")
    print(f"real-time factor without recording: median {statistics.median(without):.2f} "
          f"(min {min(without):.2f}, max {max(without):.2f}) over {args.throws} throws")
    print(f"real-time factor with recording:    median {statistics.median(with_recording):.2f} "
          f"(min {min(with_recording):.2f}, max {max(with_recording):.2f})")


if __name__ == "__main__":
    main()
