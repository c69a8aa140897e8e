"""The drake-catch command, run in a subprocess as a user runs it."""

import subprocess
import sys


def run_cli(*args, cwd=None, timeout=900):
    return subprocess.run([sys.executable, "-m", "drake_catch.cli", *args],
                          capture_output=True, text=True, cwd=cwd, timeout=timeout)
