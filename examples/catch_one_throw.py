"""Build the catching cell from a scenario and run one throw, as you would in your own code.

    python examples/catch_one_throw.py [scenario.yaml]

Prints the judged outcome and the oracle's final interception estimate, both in the
paper's frame (X horizontal, Y vertical, Z depth; the interception plane at Z = -0.4 m).
"""

import sys

from drake_catch.cell import build_cell
from drake_catch.scenario import load_scenario


def main() -> None:
    scenario = load_scenario(sys.argv[1] if len(sys.argv) > 1 else None)
    # The default latency is the paper's preset (128-176 ms per estimate, one at a
    # time); a fixed 0 gives the physical limit.
    scenario.predictor.latency.preset = "paper"
    cell = build_cell(scenario)

    throw = cell.sample_throw(distance_m=6.70, seed=42)
    print(f"release at {throw.position_m.round(2)} m, {throw.velocity_m_s.round(2)} m/s")

    outcome = cell.simulate(throw).outcome
    context = cell.simulator().get_context()
    estimate = cell.predictor.GetOutputPort("intercept").Eval(
        cell.predictor.GetMyContextFromRoot(context))

    print(f"outcome: {outcome.outcome}, miss distance {100 * outcome.miss_distance_m:.1f} cm, "
          f"time of flight {outcome.time_of_flight_s:.3f} s")
    print(f"last estimate: {estimate}")


if __name__ == "__main__":
    main()
