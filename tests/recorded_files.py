"""Recorded throws made here, with an integrator independent of drake_catch's own, and
written in each supported file format."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

G = 9.81
RATE_HZ = 120.0
PLANE_X_M = 4.5  # the lab's plane x = 4.5 m that each throw crosses


@dataclass(frozen=True)
class LabThrow:
    """A throw along +x in a lab frame with z up, and its exact crossing of x = PLANE_X_M."""

    release_m: tuple[float, float, float]
    velocity_m_s: tuple[float, float, float]
    drag_per_m: float
    crossing_time_s: float = 0.0  # from the release
    crossing_m: tuple[float, float, float] = (0.0, 0.0, 0.0)


def _flow(_, state, k):
    v = state[3:]
    return np.concatenate([v, np.array([0.0, 0.0, -G]) - k * np.linalg.norm(v) * v])


def fly(throw: LabThrow, duration_s: float, times: np.ndarray) -> tuple[LabThrow, np.ndarray]:
    """Positions at `times` (from the release) by DOP853, and the throw with its crossing."""
    def plane(_, state, k):
        return state[0] - PLANE_X_M
    plane.terminal = False
    solution = solve_ivp(_flow, (0.0, duration_s), [*throw.release_m, *throw.velocity_m_s],
                         method="DOP853", rtol=1e-11, atol=1e-12, t_eval=times,
                         events=plane, args=(throw.drag_per_m,))
    t_cross = float(solution.t_events[0][0])
    crossing = tuple(map(float, solution.y_events[0][0][:3]))
    return (LabThrow(throw.release_m, throw.velocity_m_s, throw.drag_per_m, t_cross, crossing),
            solution.y[:3].T)


def lab_recording(throws: list[LabThrow], flight_s: float = 1.15, rest_s: float = 0.5,
                  wind_up_s: float = 0.15, seed: int = 0):
    """(t, positions, throws with crossings, release times): rest in the hand, a wind-up
    at constant acceleration to the release, the free flight, a 50 ms stop, rest."""
    rng = np.random.default_rng(seed)
    dt = 1.0 / RATE_HZ
    t_all, p_all, done, releases = [], [], [], []
    t = 0.0
    for throw in throws:
        release = np.asarray(throw.release_m)
        v0 = np.asarray(throw.velocity_m_s)
        start = release - 0.5 * v0 * wind_up_s  # constant acceleration from rest
        for _ in range(int(rest_s * RATE_HZ)):
            t_all.append(t)
            p_all.append(start + rng.normal(0, 0.0003, 3))
            t += dt
        t_wind = t
        while t < t_wind + wind_up_s:
            s = t - t_wind
            t_all.append(t)
            p_all.append(start + 0.5 * (v0 / wind_up_s) * s * s)
            t += dt
        t_release = t_wind + wind_up_s
        times = np.arange(t, t_release + flight_s, dt)
        throw, flight = fly(throw, flight_s, times - t_release)
        done.append(throw)
        releases.append(t_release)
        t_all += list(times)
        p_all += list(flight)
        t = times[-1] + dt
        end = flight[-1]
        for _ in range(int(rest_s * RATE_HZ)):  # stopped in 1 sample, then at rest
            t_all.append(t)
            p_all.append(end + rng.normal(0, 0.0003, 3))
            t += dt
    return np.array(t_all), np.array(p_all), done, releases


def two_throws() -> list[LabThrow]:
    k = 0.06  # our Piglet's rho Cd A / 2m
    return [LabThrow((0.2, 0.1, 1.6), (5.6, 0.15, 3.6), k),
            LabThrow((0.1, -0.2, 1.5), (5.6, -0.1, 4.2), k)]


def write_generic(path: Path, t, p, up_line: str = "# up: +z",
                  header: str = "t [ms],x [mm],y [mm],z [mm],quality") -> Path:
    lines = ["# drake-catch test throws, lab frame", up_line, header]
    for ti, pi in zip(t, p):
        cells = ["" if np.isnan(v) else f"{1000 * v:.3f}" for v in pi]
        lines.append(f"{1000 * ti:.4f},{cells[0]},{cells[1]},{cells[2]},1")
    path.write_text("\n".join(lines) + "\n")
    return path


def write_motive(path: Path, t, p) -> Path:
    """Motive 1.23 export, metres, Y up: (X, Y, Z) = (x, z, -y) of the lab."""
    header = ("Format Version,1.23,Take Name,throws,Capture Frame Rate,120.000000,"
              "Export Frame Rate,120.000000,Rotation Type,Quaternion,Length Units,Meters,"
              "Coordinate Space,Global")
    body = ["Rigid Body"] * 7
    lines = [header, "",
             ",," + ",".join(["Marker"] * 3 + body),
             ",," + ",".join(["stick"] * 3 + ["piglet"] * 7),
             ",," + ",".join(["1"] * 3 + ["2"] * 7),
             ",," + ",".join(["Position"] * 3 + ["Rotation"] * 4 + ["Position"] * 3),
             "Frame,Time (Seconds)," + ",".join(["X", "Y", "Z"] + ["X", "Y", "Z", "W"]
                                                 + ["X", "Y", "Z"])]
    for i, (ti, pi) in enumerate(zip(t, p)):
        motive = np.array([pi[0], pi[2], -pi[1]])
        cells = ["" if np.isnan(v) else f"{v:.6f}" for v in motive]
        lines.append(f"{i},{ti:.6f},0.1,0.2,0.3,0,0,0,1," + ",".join(cells))
    path.write_text("\n".join(lines) + "\n")
    return path


def write_qualisys(path: Path, t, p) -> Path:
    """QTM TSV export, millimetres, Z up, a marker not seen written as zeros."""
    lines = [f"NO_OF_FRAMES\t{len(t)}", "NO_OF_CAMERAS\t8", "NO_OF_MARKERS\t2",
             f"FREQUENCY\t{RATE_HZ:g}", "NO_OF_ANALOG\t0", "ANALOG_FREQUENCY\t0",
             "DESCRIPTOR\t--", "TIME_STAMP\t2026-12-15, 07:00:00.000\t1.0",
             "DATA_INCLUDED\t3D", "MARKER_NAMES\twand\tpiglet", "TRAJECTORY_TYPES\t-\t-",
             "Frame\tTime\twand X\twand Y\twand Z\tpiglet X\tpiglet Y\tpiglet Z"]
    for i, (ti, pi) in enumerate(zip(t, p)):
        cells = ["0.000"] * 3 if np.any(np.isnan(pi)) else [f"{1000 * v:.3f}" for v in pi]
        lines.append(f"{i + 1}\t{ti - t[0]:.5f}\t1.0\t2.0\t3.0\t" + "\t".join(cells))
    path.write_text("\n".join(lines) + "\n")
    return path


def write_motive_take(path: Path, t, markers: dict[str, np.ndarray]) -> Path:
    """A Motive export as a lab's take comes: Z up (the lab frame as it is), millimetres,
    no rigid body, only `Unlabeled NNNN` markers, each NaN (an empty cell) when lost."""
    header = ("Format Version,1.23,Take Name,take,Capture Frame Rate,120.000000,"
              "Export Frame Rate,120.000000,Rotation Type,Quaternion,Length Units,Millimeters,"
              "Coordinate Space,Global")
    names = list(markers)
    lines = [header, "",
             ",," + ",".join(["Marker"] * 3 * len(names)),
             ",," + ",".join(name for name in names for _ in range(3)),
             ",," + ",".join(f"{i + 1}" for i in range(len(names)) for _ in range(3)),
             ",," + ",".join(["Position"] * 3 * len(names)),
             "Frame,Time (Seconds)," + ",".join(["X", "Y", "Z"] * len(names))]
    for i, ti in enumerate(t):
        cells = ["" if np.isnan(v) else f"{1000 * v:.3f}" for name in names
                 for v in markers[name][i]]
        lines.append(f"{i},{ti:.6f}," + ",".join(cells))
    path.write_text("\n".join(lines) + "\n")
    return path
