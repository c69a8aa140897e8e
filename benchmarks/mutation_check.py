"""Issue 11's mutation check: break one thing at a time and see which tests fail.

    python benchmarks/mutation_check.py [--tests FILE ...]

Each mutation below is applied to a fresh `git worktree` of HEAD (your working tree is
not touched), the tests are run there, and the failing ones are printed. A mutation that
no test catches is a hole in the suite. Prints; asserts nothing.
"""

import argparse
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
# name: (file, text, replacement)
MUTATIONS = {
    "EKF without its drag term": (
        "drake_catch/prediction/ekf.py",
        "GRAVITY_P_M_S2 - k * np.linalg.norm(v) * v",
        "GRAVITY_P_M_S2 - 0.0 * k * np.linalg.norm(v) * v"),
    "judge's rest timer not reset by an interruption": (
        "drake_catch/judge.py",
        "        rest_since = None\n",
        "        rest_since = s.at_rest_since_s\n"),
    "colour filter's hue range open to every hue": (
        "drake_catch/perception/colour_filter.py",
        "mask = cv2.inRange(hsv, np.array(perception.hsv_lower, np.uint8),",
        "mask = cv2.inRange(hsv, np.array([0, *perception.hsv_lower[1:]], np.uint8),"),
}
DEFAULT_TESTS = ["tests/test_ekf.py", "tests/test_judge.py", "tests/test_camera.py",
                 "tests/test_track_predictor.py", "tests/test_aerodynamics.py",
                 "tests/test_side_camera.py", "tests/test_calibration.py"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tests", nargs="+", default=DEFAULT_TESTS)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        tree = Path(scratch) / "tree"
        subprocess.run(["git", "worktree", "add", "--detach", "-q", str(tree), "HEAD"],
                       cwd=ROOT, check=True)
        try:
            for name, (path, old, new) in MUTATIONS.items():
                target = tree / path
                original = target.read_text()
                if original.count(old) != 1:
                    print(f"## {name}: the code to mutate is not found once in {path}")
                    continue
                target.write_text(original.replace(old, new))
                result = subprocess.run(
                    [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                     *args.tests], cwd=tree, capture_output=True, text=True,
                    env={"PYTHONPATH": str(tree), "PATH": "/usr/bin:/bin"})
                target.write_text(original)
                failed = sorted(set(re.findall(r"^FAILED (\S+)", result.stdout, re.M)))
                lines = result.stdout.strip().splitlines()
                print(f"## {name}: {lines[-1] if lines else result.stderr[-300:]}")
                for test in failed:
                    print(f"   {test}")
                if not failed:
                    print("   NOT CAUGHT by these tests")
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(tree)], cwd=ROOT)


if __name__ == "__main__":
    main()
