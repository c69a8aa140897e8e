"""Run the predictors on recorded throws, as you would on your own motion-capture files.

    python examples/evaluate_recorded_throws.py [FILE_OR_DIR] [--drag-per-m K]

Without a file it first writes a synthetic recording (a tennis ball, k = 0.02 1/m,
thrown three times along +x in a z-up lab at 120 Hz, integrated by SciPy) in the
generic CSV format, so that you can see the format and the report. Then it runs
`drake-catch evaluate-predictors` on it: 30 Hz, 1 cm noise, the plane 50 ms before
each free flight ends, and prints the crossing error per predictor and lead time.
"""

import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

TENNIS_BALL_DRAG_PER_M = 0.5 * 1.2 * 0.55 * np.pi * 0.0335**2 / 0.057  # rho Cd A / 2m


def synthetic_recording(path: Path, drag_per_m: float, rate_hz: float = 120.0) -> Path:
    """Three throws: 0.4 s at rest in the hand, 0.15 s wind-up, 1 s of free flight."""
    rng = np.random.default_rng(1)
    rows, t = [], 0.0
    for release, velocity in (((0.0, 0.0, 1.6), (7.0, 0.2, 3.0)),
                              ((0.0, 0.1, 1.5), (6.5, -0.1, 3.5)),
                              ((0.0, -0.1, 1.7), (7.5, 0.0, 2.6))):
        release, velocity = np.array(release), np.array(velocity)
        hand = release - 0.5 * velocity * 0.15
        for s in np.arange(0.0, 0.55, 1.0 / rate_hz):  # rest, then constant acceleration
            p = hand if s < 0.4 else hand + 0.5 * velocity / 0.15 * (s - 0.4) ** 2
            rows.append((t + s, *(p + rng.normal(0.0, 0.0005, 3))))
        t += 0.55
        flight = solve_ivp(
            lambda _, x: np.r_[x[3:], np.array([0, 0, -9.81]) - drag_per_m
                               * np.linalg.norm(x[3:]) * x[3:]],
            (0.0, 1.0), np.r_[release, velocity], t_eval=np.arange(0.0, 1.0, 1.0 / rate_hz),
            rtol=1e-10, atol=1e-10)
        rows += [(t + s, *x[:3] + rng.normal(0.0, 0.0005, 3))
                 for s, x in zip(flight.t, flight.y.T)]
        t += 1.0
    lines = ["# synthetic tennis-ball throws (examples/evaluate_recorded_throws.py)",
             "# up: +z", "t [s],x [m],y [m],z [m]"]
    lines += [",".join(f"{v:.5f}" for v in row) for row in rows]
    path.write_text("\n".join(lines) + "\n")
    return path


def main() -> None:
    args = sys.argv[1:]
    with tempfile.TemporaryDirectory() as folder:
        if not args or args[0].startswith("--"):
            recording = synthetic_recording(Path(folder) / "tennis_ball.csv",
                                            TENNIS_BALL_DRAG_PER_M)
            print(f"wrote a synthetic recording: {recording}")
            args = [str(recording), "--drag-per-m", f"{TENNIS_BALL_DRAG_PER_M:.4f}", *args]
        out = Path(folder) / "report"
        command = [sys.executable, "-m", "drake_catch", "evaluate-predictors", *args,
                   "--out", str(out), "--predictors", "ekf", "ballistic"]
        result = subprocess.run(command)
        if result.returncode == 0:
            print((out / "report.md").read_text())
        sys.exit(result.returncode)


if __name__ == "__main__":
    main()
