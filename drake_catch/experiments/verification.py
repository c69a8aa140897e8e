"""Whether a reused record is the throw that today's code simulates.

`experiment compare --reuse` takes records from earlier runs and re-simulates a sample
of them (`--verify N`), written to VERIFICATION beside the records; a record is reused
only if its re-simulation agrees with it on what precedes the first contact.
"""

from __future__ import annotations

import math

VERIFICATION = "verification.jsonl"


def same_throw(stored: dict, simulated: dict) -> list[str]:
    """The record keys on which two records of one throw disagree.

    Compared: whether it was caught, and everything decided before the toy first touches
    the basket (the throw, the flight, what the sensors saw and the pipeline estimated,
    when the arm reached its goal), numbers within REPRODUCTION_REL_TOL of their size
    plus REPRODUCTION_ABS_TOL. The same code on another CPU gives these to 1e-8 (the
    flight) to about 2 % (the arm's timing). What happens after contact (peaks, where a
    bouncing toy ends up, the kind of miss) is chaotic: another CPU's rounding changed
    the peak torques of a throw that hit the rim by up to 2x, so it is not compared.
    """
    return [key for key in COMPARED_KEYS
            if (key in stored) != (key in simulated)
            or (key in stored and not _close(stored[key], simulated[key]))]


# The keys same_throw compares: the outcome, and what precedes the first contact.
COMPARED_KEYS = ("caught", "crossed_plane", "release_position_m", "release_speed_m_s",
                 "release_angle_deg", "spin_rad_s", "aim_xy_m", "intended_flight_time_s",
                 "time_of_flight_s", "crossing_xy_m", "detections_camera", "detections_radar",
                 "detections_side_camera", "final_estimate_time_s", "final_intercept_xy_m",
                 "final_intercept_error_m", "time_to_goal_s")
REPRODUCTION_REL_TOL = 0.05
REPRODUCTION_ABS_TOL = 0.005  # [m, s]: the record's units


def _close(a, b) -> bool:
    if isinstance(a, bool) or isinstance(b, bool) or a is None or b is None:
        return a == b
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        if len(a) != len(b) or not all(isinstance(v, (int, float)) for v in [*a, *b]):
            return a == b
        size, gap = math.hypot(*a), math.dist(a, b)
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)):
        size, gap = abs(a), abs(a - b)
    else:
        return a == b
    return gap <= REPRODUCTION_REL_TOL * size + REPRODUCTION_ABS_TOL
