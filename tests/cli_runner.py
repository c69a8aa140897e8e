"""The drake-catch command, run in a subprocess as a user runs it."""

import subprocess
import sys


def run_cli(*args, cwd=None, timeout=900):
    return subprocess.run([sys.executable, "-m", "drake_catch", *args],
                          capture_output=True, text=True, cwd=cwd, timeout=timeout)


def assert_one_line_error(result, fragment):
    """Bad input: exit code 2 and one line on stderr that names it, no traceback."""
    assert result.returncode == 2, result.stderr
    assert fragment in result.stderr, result.stderr
    assert len(result.stderr.strip().splitlines()) == 1 and "Traceback" not in result.stderr
