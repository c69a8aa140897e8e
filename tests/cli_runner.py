"""The drake-catch command, run in a subprocess as a user runs it."""

import os
import signal
import subprocess
import sys
import time


def run_cli(*args, cwd=None, timeout=900):
    return subprocess.run([sys.executable, "-m", "drake_catch", *args],
                          capture_output=True, text=True, cwd=cwd, timeout=timeout)


def assert_refused(code: int, stderr: str, fragment: str) -> None:
    """Bad input: exit code 2 and one line on stderr that names it, no traceback."""
    assert code == 2, stderr
    assert fragment in stderr, stderr
    assert len(stderr.strip().splitlines()) == 1 and "Traceback" not in stderr, stderr


def assert_one_line_error(result: subprocess.CompletedProcess, fragment: str) -> None:
    """assert_refused for a run_cli or run_main result."""
    assert_refused(result.returncode, result.stderr, fragment)


def run_main(*args) -> subprocess.CompletedProcess:
    """The same command in this process (drake_catch.commands.main), shaped like run_cli's
    result: for bad input, where a new Python process adds only its start-up time."""
    import contextlib
    import io

    from drake_catch.commands import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(list(args))
        except SystemExit as exit_:  # --help and --version exit from argparse
            code = exit_.code if isinstance(exit_.code, int) else 1
    return subprocess.CompletedProcess(["drake-catch", *args], code, out.getvalue(),
                                       err.getvalue())


def kill_after_records(argv: list[str], journal, records: int = 2,
                       timeout_s: float = 300.0) -> bytes:
    """Starts a command (argv, in its own process group), kills the group with SIGKILL
    once `journal` holds `records` lines, and returns the journal as the kill left it."""
    process = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                               start_new_session=True)
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline and process.poll() is None:
        if journal.exists() and journal.read_text().count("\n") >= records:
            break
        time.sleep(0.05)
    assert process.poll() is None, "finished before it could be killed"
    os.killpg(process.pid, signal.SIGKILL)  # the command and its workers
    process.wait()
    return journal.read_bytes()
