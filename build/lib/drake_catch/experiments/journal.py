"""Results as JSON Lines: one record per throw, flushed and fsynced as it ends.

A run killed at any moment leaves every finished record on disk; at most one line, the
one being written, is incomplete. Reading drops (and truncates away) such a line, so a
re-run simulates that throw again: nothing is lost and nothing is duplicated.
"""

from __future__ import annotations

import json
import os
from pathlib import Path


class JournalError(ValueError):
    """A results file that is not an experiment's; the message is one line."""


class Journal:
    """An append-only JSON Lines file of records, each with a unique `job` key."""

    def __init__(self, path: Path):
        self.path = Path(path)

    def load(self) -> list[dict]:
        """The complete records, in order; an incomplete last line is removed."""
        if not self.path.exists():
            return []
        data = self.path.read_bytes()
        records, good_length, position = [], 0, 0
        for line in data.splitlines(keepends=True):
            position += len(line)
            if not line.endswith(b"\n"):
                break  # cut off mid-write
            try:
                record = json.loads(line)
            except json.JSONDecodeError:
                raise JournalError(f"{self.path}: line {len(records) + 1} is not a JSON "
                                 "record; the file is not an experiment's results") from None
            if not isinstance(record, dict) or "job" not in record:
                raise JournalError(f"{self.path}: line {len(records) + 1} has no 'job' key; "
                                 "the file is not an experiment's results")
            records.append(record)
            good_length = position
        if good_length < len(data):
            with open(self.path, "r+b") as stream:
                stream.truncate(good_length)
                os.fsync(stream.fileno())
        return records

    def append(self, record: dict) -> None:
        """Adds one record and makes it durable before returning."""
        line = json.dumps(record, sort_keys=True) + "\n"
        with open(self.path, "a", encoding="utf-8") as stream:
            stream.write(line)
            stream.flush()
            os.fsync(stream.fileno())
