"""Throw each object the scenario knows, seen by the colour filter and the radar.

    python examples/throw_other_objects.py [--seed 1000] [--padded]

For each of piglet, tennis_ball, foam_ball and bottle: the scenario for that object
(`Scenario.for_object`, as `throw: object:` does in a file), the sensors' pipeline
(colour filter, radar, EKF), one seeded throw; prints the outcome, the detections and
how far the last estimate was from where the object crossed the plane. `--padded`
catches them in the padded cup of examples/scenarios/padded_basket.yaml (a memory-foam pad
on the cup's bottom, drake_catch/world/foam_pad.py), which keeps the tennis ball.
"""

import argparse
from pathlib import Path

from drake_catch.cell import build_cell
from drake_catch.scenario import Scenario, load_scenario
from drake_catch.scenario.objects import OBJECTS
from drake_catch.seeds import distance_for_seed

PADDED_BASKET = Path(__file__).parent / "scenarios" / "padded_basket.yaml"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=1000)  # tuning block
    parser.add_argument("--padded", action="store_true", help="the padded cup")
    args = parser.parse_args()
    padded = load_scenario(PADDED_BASKET).robot.basket_mount if args.padded else None
    for name in OBJECTS:
        scenario = Scenario.for_object(name)
        if padded is not None:
            scenario.robot.basket_mount = padded
        scenario.predictor.name = "ekf"
        cell = build_cell(scenario)
        throw = cell.sample_throw(distance_for_seed(args.seed, scenario.throw.distances_m),
                                  args.seed)
        result = cell.simulate(throw)
        error = result.perception.final_intercept_error_m
        print(f"{name:>12}: {result.outcome.outcome:<11} "
              f"{result.perception.detections_camera} camera and "
              f"{result.perception.detections_radar} radar detections, last estimate "
              f"{'-' if error is None else f'{100 * error:.1f} cm'} off")


if __name__ == "__main__":
    main()
