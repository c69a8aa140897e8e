"""Writing files so that a reader never sees half of one: temporary file, fsync, rename."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


def write_bytes_atomically(path: Path, data: bytes) -> None:
    """Writes `data` to `path` through a temporary file in the same folder."""
    path = Path(path)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(handle, "wb") as stream:
            stream.write(data)
            stream.flush()
            os.fsync(stream.fileno())
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(temporary, 0o666 & ~umask)
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def write_text_atomically(path: Path, text: str) -> None:
    write_bytes_atomically(path, text.encode("utf-8"))


def refresh_file(path: Path, refresh) -> str:
    """Rewrites a text file with `refresh(text)` if that changes it; returns the old text.

    For the files whose generated blocks (the README's headline, the results page's
    studies) are made again from the committed results.
    """
    text = Path(path).read_text(encoding="utf-8")
    new = refresh(text)
    if new != text:
        write_text_atomically(Path(path), new)
    return text

