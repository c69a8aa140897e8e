"""What a real Panda's safety layer makes of a catch: one throw, three ways.

    python examples/robot_safety.py [--seed 100] [--distance 5.12]

The same throw (the oracle behind the paper's latency) caught in the paper's rigid cup
with Franka's safety layer at the ROS 2 driver's collision thresholds (the default
thresholds), the same with the safety layer off (the violation is recorded, the throw
goes on), and in the default sprung basket at the ROS 2 thresholds. Each line gives the
outcome, the first limit broken, and the peak external joint torque and end-effector
force of the impact.
"""

import argparse

from drake_catch.cell import build_cell
from drake_catch.scenario import Scenario


def settings() -> dict[str, Scenario]:
    rigid = Scenario()
    rigid.robot.basket_mount.kind = "rigid"
    rigid_off = Scenario()
    rigid_off.robot.basket_mount.kind = "rigid"
    rigid_off.judge.robot_safety = False
    return {"rigid cup, ROS 2 thresholds": rigid, "rigid cup, safety off": rigid_off,
            "sprung cup, ROS 2 thresholds": Scenario()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=100)
    parser.add_argument("--distance", type=float, default=5.12)
    args = parser.parse_args()
    for label, scenario in settings().items():
        cell = build_cell(scenario)
        outcome = cell.simulate(cell.sample_throw(args.distance, args.seed)).outcome
        print(f"{label:29s} {outcome.outcome:8s} first limit broken: "
              f"{outcome.safety_violation or 'none'}; peak external torque "
              f"{max(outcome.peak_external_torque_nm):.0f} N m, force "
              f"{max(outcome.peak_external_wrench[:3]):.0f} N")


if __name__ == "__main__":
    main()
