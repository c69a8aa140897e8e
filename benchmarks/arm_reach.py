"""How fast the Panda's joints can move the basket in the interception plane.

    python benchmarks/arm_reach.py [--home X Y] [--tilt DEG]

For the centred and the agile home posture, with the basket's orientation held and with
its spin free, prints the basket's speed and acceleration from rest along each in-plane
direction and the slowest, under Franka's joint limits (90 % of the velocity limits, as
the differential IK uses them), next to the Cartesian limits the velocity controller
assumes (1.7 m/s, 13 m/s^2). Also at the eight points around home where the agile
search judges a posture. Asserts nothing.
"""

import argparse
import math

import numpy as np

from drake_catch.control.home_pose import (
    AGILE_TEST_OFFSETS_M,
    basket_axis_world,
    home_ik,
    make_robot_plant,
    solve_home_posture,
)
from drake_catch.control.reach import plane_reach
from drake_catch.frames import plane_point_to_world


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--home", type=float, nargs=2, default=[0.0, 0.30])
    parser.add_argument("--tilt", type=float, default=35.0)
    args = parser.parse_args()
    plant, _ = make_robot_plant()
    limits = 0.9 * plant.GetVelocityUpperLimits()
    axis = basket_axis_world(args.tilt)
    directions = {"X": (1.0, 0.0, 0.0), "Y": (0.0, 1.0, 0.0),
                  "diagonal": (math.sqrt(0.5), math.sqrt(0.5), 0.0),
                  "anti-diagonal": (math.sqrt(0.5), -math.sqrt(0.5), 0.0)}
    print("Cartesian limits the controller assumes: 1.70 m/s, 13.0 m/s^2\n")
    for posture in ("centred", "agile"):
        for free_spin in (False, True):
            q = np.array(solve_home_posture(*args.home, args.tilt, posture, free_spin))
            label = f"{posture}, spin {'free' if free_spin else 'held'}"
            print(f"{label}: q = {np.round(q, 2).tolist()}")
            for name, d in directions.items():
                r = plane_reach(plant, q, limits, free_spin, directions_P=[d])
                print(f"  along {name:13s} {r.speed_m_s:5.2f} m/s  "
                      f"{r.acceleration_m_s2:5.1f} m/s^2")
            worst = plane_reach(plant, q, limits, free_spin)
            around = [worst]
            for offset in AGILE_TEST_OFFSETS_M:
                point = np.asarray(args.home) + np.asarray(offset)
                q_near = home_ik(plant, plane_point_to_world(point), axis,
                                  plant.GetPositionLowerLimits(),
                                  plant.GetPositionUpperLimits(), q, q)
                if q_near is not None:
                    around.append(plane_reach(plant, q_near, limits, free_spin))
            print(f"  slowest at home {worst.speed_m_s:.2f} m/s, "
                  f"{worst.acceleration_m_s2:.1f} m/s^2; over home and the "
                  f"{len(around) - 1} points around it "
                  f"{min(r.speed_m_s for r in around):.2f} m/s, "
                  f"{min(r.acceleration_m_s2 for r in around):.1f} m/s^2\n")


if __name__ == "__main__":
    main()
