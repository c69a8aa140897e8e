"""Headless Chromium for the tests that look at a page or a picture as a reader would."""

import os
import signal
import subprocess


def screenshot(page, shot, folder, attempts: int = 3, timeout_s: float = 120.0,
               window: tuple[int, int] = (640, 480)) -> str | None:
    """Renders the page headless; None when a screenshot was written, else why not.

    Retried, since a headless start can hang now and then; software WebGL on a loaded
    2-core machine has taken over 60 s for the page's 4 s of virtual time. A written
    screenshot counts whatever the exit status (Chromium can exit non-zero on shutdown
    after writing it); the pixel checks decide whether it shows the scene. Output goes to
    a file, not a pipe (Chromium's helpers can outlive it), and a hung attempt is killed
    with its whole process group."""
    failures = []
    for attempt in range(attempts):
        log = folder / f"chromium_{attempt}.log"
        with log.open("w") as stream:
            process = subprocess.Popen(
                ["chromium", "--headless=new", "--no-sandbox", "--disable-gpu",
                 "--disable-background-networking", "--disable-component-update",
                 "--disable-sync", "--no-first-run", "--disable-dev-shm-usage",
                 f"--user-data-dir={folder / f'profile_{attempt}'}",
                 "--enable-unsafe-swiftshader", f"--window-size={window[0]},{window[1]}",
                 "--virtual-time-budget=4000", f"--screenshot={shot}", page.as_uri()],
                stdout=stream, stderr=subprocess.STDOUT, start_new_session=True)
            try:
                process.wait(timeout=timeout_s)
                status = f"exit {process.returncode}"
            except subprocess.TimeoutExpired:
                os.killpg(process.pid, signal.SIGKILL)
                process.wait()
                status = f"hung over {timeout_s:.0f} s"
        if shot.exists() and shot.stat().st_size > 0:
            return None
        lines = [line for line in log.read_text(errors="replace").splitlines()
                 if "dbus" not in line and "GL Driver Message" not in line]
        failures.append(f"attempt {attempt + 1}: {status}, no screenshot; log: "
                        + " | ".join(lines[-4:]))
    return "\n".join(failures)
