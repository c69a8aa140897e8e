"""Free flights in a recording, and each one in the paper's frame with its plane crossing.

A sample is in free flight when its acceleration (a Savitzky-Golay fit, `window_s`
wide: 1 mm of noise at 120 Hz becomes 0.6 m/s^2) is gravity plus at most a drag along
its velocity: the part of a - g across the velocity is under `accel_tolerance_m_s2`,
and along it between -`max_drag_m_s2` (a decelerating drag) and +tolerance, at a speed
of at least `min_speed_m_s`. A hand that carries, releases or catches the object, and
an object at rest, fail it. Runs of free samples at least `min_duration_s` long and
`min_travel_m` long horizontally are flights (breaks of up to `max_flicker_s`, noise,
are closed first). Gaps in the data up to `max_gap_s` are bridged by interpolation;
longer ones split the data.

Each flight is turned into the frame the predictors use (drake_catch.frames): Y up, Z
against the flight's horizontal travel (so the object comes toward -Z), X = Y x Z; the
origin is shifted along Z so that the evaluation plane is the paper's Z = -0.4 m. The
plane is vertical: by default ("auto") across the travel, where the object was
`plane_before_end_s` before the end of its free flight; or given in the recording's
frame as `x=2.5` (the plane x = 2.5 m).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, replace
from typing import NamedTuple

import numpy as np

from drake_catch.frames import GRAVITY_M_S2, INTERCEPTION_PLANE_Z_M
from drake_catch.recorded.formats import AXES, Recording, RecordingError, Up


class PlaneError(RecordingError):
    """An evaluation plane that cannot be used (bad input, not a take without a flight)."""


@dataclass(frozen=True)
class FlightSearch:
    """How free flights are told from the rest of a recording."""

    window_s: float = 0.1
    max_flicker_s: float = 0.025
    accel_tolerance_m_s2: float = 3.0
    max_drag_m_s2: float = 20.0
    min_speed_m_s: float = 1.5
    min_duration_s: float = 0.25
    min_travel_m: float = 1.0
    max_gap_s: float = 0.05
    plane_before_end_s: float = 0.05


@dataclass(frozen=True)
class Plane:
    """The evaluation plane: "auto", or the recording's plane `axis` = `value_m`."""

    axis: int | None = None
    value_m: float = 0.0

    @staticmethod
    def parse(text: str) -> Plane:
        if text.strip().lower() == "auto":
            return Plane()
        match = re.fullmatch(r"\s*([xyzXYZ])\s*=\s*([-+0-9.eE]+)\s*", text)
        try:
            value = float(match.group(2)) if match else math.nan
        except ValueError:
            value = math.nan
        if match is None or not math.isfinite(value):
            raise PlaneError(f"--plane {text!r}: expected auto or AXIS=METRES in the "
                                 "recording's frame, such as x=2.5")
        return Plane(AXES.index(match.group(1).lower()), value)


@dataclass(frozen=True)
class Flight:
    """One free flight in the paper's frame, and where and when it crosses the plane."""

    source: str
    number: int  # 1, 2, ... in the recording
    time_s: np.ndarray  # (M,), the recording's clock
    position_m: np.ndarray  # (M, 3), paper frame
    crossing_time_s: float
    crossing_xy_m: tuple[float, float]


def _uniform(recording: Recording, search: FlightSearch):
    """The recording on a uniform clock at its median step, short gaps interpolated."""
    t = recording.time_s
    dt = float(np.median(np.diff(t)))
    clock = np.arange(t[0], t[-1] + 0.5 * dt, dt)
    seen = np.all(np.isfinite(recording.position_m), axis=1)
    if seen.sum() < 2:
        raise RecordingError(f"{recording.source}: the object is seen in {seen.sum()} "
                             "sample(s), expected a trajectory")
    positions = np.column_stack([np.interp(clock, t[seen], recording.position_m[seen, i])
                                 for i in range(3)])
    # A sample counts as seen if a seen sample lies within max_gap_s / 2 on both sides.
    seen_times = t[seen]
    right = np.searchsorted(seen_times, clock)
    after = seen_times[np.minimum(right, len(seen_times) - 1)]
    before = seen_times[np.maximum(right - 1, 0)]
    bridged = (after - before <= search.max_gap_s + 1e-9) | np.isin(clock, seen_times)
    return clock, dt, positions, bridged


def _longest_gap_s(recording: Recording) -> float:
    """The longest time between two samples in which the object is seen [s]."""
    t = recording.time_s
    seen = np.all(np.isfinite(recording.position_m), axis=1)
    return float(np.max(np.diff(np.concatenate([t[:1], t[seen]]))))


def _true_runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """The [start, end) index ranges where the mask is True."""
    edges = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)))


def up_frame(up) -> np.ndarray:
    """The rotation from the recording's frame to a right-handed one with Y' up.

    X' and Z' are the recording's horizontal axes in its order (Z' negated if needed).
    """
    others = [i for i in range(3) if i != up.axis]
    rotation = np.zeros((3, 3))
    rotation[0, others[0]], rotation[1, up.axis], rotation[2, others[1]] = 1.0, up.sign, 1.0
    if np.linalg.det(rotation) < 0:
        rotation[2] *= -1.0
    return rotation


class Motion(NamedTuple):
    """A recording on its uniform clock, in its own frame, filtered.

    Its Savitzky-Golay velocity and acceleration are None when it is shorter than one
    filter window.
    """

    clock_s: np.ndarray
    dt_s: float
    position_m: np.ndarray
    seen: np.ndarray
    window: int  # samples
    velocity_m_s: np.ndarray | None
    acceleration_m_s2: np.ndarray | None


def smoothed_motion(recording: Recording, search: FlightSearch) -> Motion:
    """The recording's motion, filtered over `search.window_s` (at least 5 samples)."""
    clock, dt, positions, seen = _uniform(recording, search)
    window = max(5, int(round(search.window_s / dt)) | 1)
    if len(clock) < window:
        return Motion(clock, dt, positions, seen, window, None, None)
    from scipy.signal import savgol_filter  # 0.8 s to import: not on every CLI start

    v = savgol_filter(positions, window, 2, deriv=1, delta=dt, axis=0)
    a = savgol_filter(positions, window, 2, deriv=2, delta=dt, axis=0)
    return Motion(clock, dt, positions, seen, window, v, a)


def free_flight_mask(recording: Recording, search: FlightSearch):
    """(clock, positions in the up_frame, free mask, |a|) on a uniform clock."""
    motion = smoothed_motion(recording, search)
    clock, dt, seen, window = motion.clock_s, motion.dt_s, motion.seen, motion.window
    # A signed permutation: rotating the filtered motion is rotating before the filter.
    rotation = up_frame(recording.up)
    p = motion.position_m @ rotation.T
    if motion.velocity_m_s is None:
        return clock, p, np.zeros(len(clock), bool), np.zeros(len(clock))
    v = motion.velocity_m_s @ rotation.T
    a = motion.acceleration_m_s2 @ rotation.T
    speed = np.linalg.norm(v, axis=1)
    direction = v / np.maximum(speed, 1e-9)[:, None]
    beyond_gravity = a - np.array([0.0, -GRAVITY_M_S2, 0.0])
    along = np.sum(beyond_gravity * direction, axis=1)
    across = np.linalg.norm(beyond_gravity - along[:, None] * direction, axis=1)
    free = ((speed >= search.min_speed_m_s) & (across <= search.accel_tolerance_m_s2)
            & (along >= -search.max_drag_m_s2) & (along <= search.accel_tolerance_m_s2))
    # A window that reaches over a gap or the ends is not trusted.
    trusted = np.convolve(seen.astype(float), np.ones(window), "same") >= window - 1e-9
    return clock, p, _close_flicker(free, int(search.max_flicker_s / dt)) & trusted, \
        np.linalg.norm(a, axis=1)


def _close_flicker(free: np.ndarray, samples: int) -> np.ndarray:
    """The mask with runs of up to `samples` False between two True samples set True."""
    closed = free.copy()
    for start, end in _true_runs(~free):
        if 0 < start and end < len(free) and end - start <= samples:
            closed[start:end] = True
    return closed


def find_flights(recording: Recording, plane: Plane | None = None,
                 search: FlightSearch | None = None) -> list[Flight]:
    """Every free flight of the recording that crosses its evaluation plane."""
    plane = plane or Plane()
    search = search or FlightSearch()
    clock, p, free, accel = free_flight_mask(recording, search)
    dt = clock[1] - clock[0]
    flights = []
    for start, end in _true_runs(free):
        if (end - start) * dt < search.min_duration_s:
            continue
        horizontal = p[end - 1, [0, 2]] - p[start, [0, 2]]
        if np.linalg.norm(horizontal) < search.min_travel_m:
            continue
        flight = _in_paper_frame(recording, len(flights) + 1, clock[start:end],
                                 p[start:end], horizontal, plane, search)
        if flight is not None:
            flights.append(flight)
    if not flights:
        raise RecordingError(f"{recording.source}: {_why_no_flight(recording, free, accel)}")
    return flights


def _why_no_flight(recording: Recording, free: np.ndarray, accel: np.ndarray) -> str:
    """The one-line reason a recording has no usable free flight."""
    gap = _longest_gap_s(recording)
    moving = accel[accel > 0]
    typical = float(np.median(moving)) if moving.size else 0.0
    hint = ""
    for factor, unit in ((1000.0, "mm"), (100.0, "cm")):
        if 0.3 * factor * GRAVITY_M_S2 < typical < 3.0 * factor * GRAVITY_M_S2:
            hint = (f"; accelerations are about {factor:.0f} times gravity: are the lengths "
                    f"in {unit} but labelled metres?")
    if gap > 0.2:
        hint += f"; the object is not seen for up to {gap:.2f} s at a time"
    if recording.other_bodies:
        hint += (f"; the file also has {', '.join(recording.other_bodies)} (choose one with "
                 "--body)")
    if not recording.up_declared:
        hint += (f"; its motion shows no up axis, so the format's default {recording.up} "
                 "was used (give --up if it is another)")
    return (f"no free flight found (acceleration within tolerance of gravity plus drag for "
            f"{free.sum()} of {len(free)} samples, median |a| {typical:.1f} m/s^2){hint}")


def _in_paper_frame(recording: Recording, number: int, t: np.ndarray, p: np.ndarray,
                    horizontal: np.ndarray, plane: Plane,
                    search: FlightSearch) -> Flight | None:
    """The flight with Y up and Z against its travel, the plane at Z = -0.4 m."""
    rotation = up_frame(recording.up)
    if plane.axis is None:
        travel = horizontal / np.linalg.norm(horizontal)
    else:
        if plane.axis == recording.up.axis:
            raise PlaneError(f"--plane {AXES[plane.axis]}=...: that axis points up; "
                                 "the plane must be vertical")
        row = 0 if rotation[0, plane.axis] != 0 else 2
        normal = np.array([1.0, 0.0]) if row == 0 else np.array([0.0, 1.0])
        travel = normal * (1.0 if normal @ horizontal >= 0 else -1.0)
    # Z against the travel (horizontal: the frame's first and third components).
    z_axis = -np.array([travel[0], 0.0, travel[1]])
    y_axis = np.array([0.0, 1.0, 0.0])
    x_axis = np.cross(y_axis, z_axis)
    depth = p @ z_axis
    if plane.axis is None:
        end_index = max(0, len(t) - 1 - int(round(search.plane_before_end_s / (t[1] - t[0]))))
        plane_depth = depth[end_index]
    else:
        # On the plane the frame's component `row` is rotation[row, axis] * value.
        along = rotation[row, plane.axis] * plane.value_m
        plane_depth = -(travel[0] if row == 0 else travel[1]) * along
    shift = INTERCEPTION_PLANE_Z_M - plane_depth
    paper = np.column_stack([p @ x_axis, p[:, 1], depth + shift])
    below = np.flatnonzero(paper[:, 2] <= INTERCEPTION_PLANE_Z_M)
    if below.size == 0 or below[0] == 0:
        return None  # the free flight does not cross the plane
    i = int(below[0])
    z0, z1 = paper[i - 1, 2], paper[i, 2]
    fraction = (z0 - INTERCEPTION_PLANE_Z_M) / (z0 - z1)
    crossing_time = float(t[i - 1] + fraction * (t[i] - t[i - 1]))
    crossing = paper[i - 1] + fraction * (paper[i] - paper[i - 1])
    return Flight(recording.source, number, t, paper, crossing_time,
                  (float(crossing[0]), float(crossing[1])))


def estimate_up(recording: Recording, search: FlightSearch | None = None) -> Up | None:
    """The recording's up axis from gravity: None if its motion does not show it.

    In free flight a toy accelerates at g, downward, plus a drag of at most about g/3;
    the median acceleration of the samples that move fast and accelerate at 0.5-2 g
    points down. It is taken if one axis carries at least 0.6 g of it.
    """
    search = search or FlightSearch()
    motion = smoothed_motion(recording, search)
    if motion.velocity_m_s is None:
        return None
    v, a = motion.velocity_m_s, motion.acceleration_m_s2
    magnitude = np.linalg.norm(a, axis=1)
    fast = (motion.seen & (np.linalg.norm(v, axis=1) >= search.min_speed_m_s)
            & (magnitude >= 0.5 * GRAVITY_M_S2) & (magnitude <= 2.0 * GRAVITY_M_S2))
    if fast.sum() < 10:
        return None
    down = np.median(a[fast], axis=0)
    axis = int(np.argmax(np.abs(down)))
    if abs(down[axis]) < 0.6 * GRAVITY_M_S2:
        return None
    return Up(axis, -float(np.sign(down[axis])))


def take_flights(recordings: list[Recording], plane: Plane | None = None,
                 search: FlightSearch | None = None) -> tuple[list[Flight], str]:
    """Every free flight of every body or marker of one take, and why if there is none.

    A body whose up axis was not declared takes the one its own motion shows (gravity).
    """
    flights, reasons = [], []
    for recording in recordings:
        if not recording.up_declared:
            found = estimate_up(recording, search)
            if found is not None and found != recording.up:
                recording = replace(recording, up=found, up_declared=True)
        try:
            flights += find_flights(recording, plane, search)
        except PlaneError:
            raise
        except RecordingError as error:
            reasons.append(str(error))
    if flights or not reasons:
        return flights, ""
    if len(recordings) == 1:
        return [], reasons[0]
    return [], (f"no free flight in any of its {len(recordings)} bodies or markers "
                f"(the first: {reasons[0]})")
