"""Recorded trajectories from motion capture: generic CSV, OptiTrack Motive CSV, Qualisys TSV.

Each reader returns a Recording: one tracked object's positions over time in the
recording's own frame, in SI units, with NaN where the object was not seen, and which
axis points up. Bad files raise RecordingError with one line naming the file, the line
or column, and what was expected.

Generic CSV (ours): comment lines start with '#'; one of them says which axis points up
(`# up: +z`); the header names the columns with their units, `t [s], x [m], y [m],
z [m]` (time in s or ms, lengths in m, cm or mm; more columns are ignored); an empty
cell or `nan` is a sample not seen.

OptiTrack Motive CSV export (format 1.2x): line 1 holds key-value pairs (`Length
Units`), line 2 is empty, lines 3-7 name each column's type (Rigid Body, Marker), asset
name, ID, field (Position, Rotation) and axis, then one row per frame: frame, time in
seconds, values; an empty cell is a frame not seen. Motive's world frame is Y up. The
first rigid body is used (else the first marker) unless one is named.

Qualisys QTM TSV export: tab-separated `KEY<TAB>value` header lines (FREQUENCY,
MARKER_NAMES), then optionally a `Frame<TAB>Time<TAB><marker> X...` header, then one row per
frame in millimetres; a marker not seen is written as 0 0 0 (or left empty). QTM's
global frame is Z up. The first marker is used unless one is named.
"""

from __future__ import annotations

import csv
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from drake_catch.arguments import UsageError

AXES = "xyz"
LENGTH_UNITS_M = {"m": 1.0, "cm": 0.01, "mm": 0.001}
TIME_UNITS_S = {"s": 1.0, "ms": 0.001}
# Motive's `Length Units` values.
MOTIVE_UNITS_M = {"meters": 1.0, "centimeters": 0.01, "millimeters": 0.001}


class RecordingError(UsageError):
    """A trajectory file that cannot be read as one; the message is one line."""


@dataclass(frozen=True)
class Up:
    """Which of the recording's axes points up: its index (0-2) and sign (+1 or -1)."""

    axis: int
    sign: float

    @staticmethod
    def parse(text: str, where: str) -> Up:
        match = re.fullmatch(r"\s*([+-]?)\s*([xyzXYZ])\s*", text)
        if match is None:
            raise RecordingError(f"{where}: up axis {text.strip()!r}, expected one of "
                                 "+x, -x, +y, -y, +z, -z")
        return Up(AXES.index(match.group(2).lower()), -1.0 if match.group(1) == "-" else 1.0)

    def __str__(self) -> str:
        return f"{'+' if self.sign > 0 else '-'}{AXES[self.axis]}"


@dataclass(frozen=True)
class Recording:
    """One object's positions over time in the recording's frame [s, m]; NaN: not seen."""

    source: str
    time_s: np.ndarray  # (N,), increasing
    position_m: np.ndarray  # (N, 3)
    up: Up
    other_bodies: tuple[str, ...] = ()  # the file's other bodies or markers
    # The up axis was said (the file's `# up:` line, or --up), not the format's default;
    # a default one is checked against gravity in the flights (recorded.flights).
    up_declared: bool = True


def read_recording(path: Path, up: Up | None = None, body: str | None = None) -> Recording:
    """The recording in `path`, by its format; `up` overrides the file's (or default) up."""
    return _read(path, up, body)[0]


def read_recordings(path: Path, up: Up | None = None,
                    body: str | None = None) -> list[Recording]:
    """Every rigid body of the file (or, without any, every marker), or just `body`.

    Motive numbers an unlabeled marker anew each time it is lost, so a take's ball may be
    any of its markers: each is a recording of its own.
    """
    return _read(path, up, body, every_body=body is None)


def _read(path: Path, up: Up | None, body: str | None,
          every_body: bool = False) -> list[Recording]:
    if not path.is_file():
        raise RecordingError(f"{path}: no such file")
    try:
        text = path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as error:
        raise RecordingError(f"{path}: cannot read it as text ({error})") from None
    lines = text.splitlines()
    if not lines:
        raise RecordingError(f"{path}: the file is empty")
    if lines[0].startswith("Format Version,"):
        recordings = _read_motive(path, lines, up, body, every_body)
    elif path.suffix.lower() == ".tsv" or lines[0].split("\t")[0] in _QUALISYS_KEYS:
        recordings = _read_qualisys(path, lines, up, body, every_body)
    else:
        recordings = [_read_generic(path, lines, up)]
    _check_times(path, recordings[0].time_s)
    return recordings


def _number(cell: str, where: str) -> float:
    cell = cell.strip()
    if cell == "" or cell.lower() in ("nan", "null"):
        return math.nan
    try:
        return float(cell)
    except ValueError:
        raise RecordingError(f"{where}: {cell!r} is not a number") from None


def _check_times(path: Path, time_s: np.ndarray) -> None:
    if len(time_s) < 2:
        raise RecordingError(f"{path}: {len(time_s)} sample(s), expected a trajectory")
    bad = np.flatnonzero(~np.isfinite(time_s))
    if bad.size:
        raise RecordingError(f"{path}: sample {bad[0] + 1} has no time")
    steps = np.diff(time_s)
    if np.any(steps <= 0):
        index = int(np.flatnonzero(steps <= 0)[0])
        raise RecordingError(f"{path}: time goes from {time_s[index]} to "
                             f"{time_s[index + 1]} s at sample {index + 2}; expected "
                             "increasing times")


# --- generic CSV -------------------------------------------------------------------

_HEADER_CELL = re.compile(r"\s*([A-Za-z_]\w*)\s*\[\s*([A-Za-z]+)\s*\]\s*")


def _read_generic(path: Path, lines: list[str], up: Up | None) -> Recording:
    comments = [(i, line) for i, line in enumerate(lines) if line.lstrip().startswith("#")]
    rows = [(i, line) for i, line in enumerate(lines)
            if line.strip() and not line.lstrip().startswith("#")]
    if up is None:
        declared = [(i, line) for i, line in comments
                    if re.match(r"\s*#\s*up\s*:", line, re.IGNORECASE)]
        if not declared:
            raise RecordingError(f"{path}: no '# up: +z' line (or --up) saying which axis "
                                 "points up")
        i, line = declared[0]
        up = Up.parse(line.split(":", 1)[1], f"{path}, line {i + 1}")
    if not rows:
        raise RecordingError(f"{path}: no header line 't [s], x [m], y [m], z [m]'")
    header_line, header = rows[0]
    cells = next(csv.reader([header]))
    columns: dict[str, tuple[int, float]] = {}
    for index, cell in enumerate(cells):
        match = _HEADER_CELL.fullmatch(cell)
        if match is None:
            continue
        name, unit = match.group(1).lower(), match.group(2).lower()
        if name not in ("t", "x", "y", "z"):
            continue
        units = TIME_UNITS_S if name == "t" else LENGTH_UNITS_M
        if unit not in units:
            raise RecordingError(f"{path}, line {header_line + 1}: column {cell.strip()!r}: "
                                 f"unit {unit!r}, expected {' or '.join(units)}")
        columns[name] = (index, units[unit])
    missing = [name for name in ("t", "x", "y", "z") if name not in columns]
    if missing:
        raise RecordingError(
            f"{path}, line {header_line + 1}: no column {', '.join(missing)}; expected a "
            "header naming t, x, y, z with units, such as 't [s], x [m], y [m], z [m]'")
    times, positions = [], []
    for line_index, line in rows[1:]:
        cells = next(csv.reader([line]))
        where = f"{path}, line {line_index + 1}"
        need = max(index for index, _ in columns.values())
        if len(cells) <= need:
            raise RecordingError(f"{where}: {len(cells)} columns, expected {need + 1}")
        index, scale = columns["t"]
        times.append(_number(cells[index], where) * scale)
        positions.append([_number(cells[columns[a][0]], where) * columns[a][1] for a in AXES])
    return Recording(str(path), np.asarray(times, float),
                     np.asarray(positions, float).reshape(-1, 3), up)


# --- OptiTrack Motive CSV ----------------------------------------------------------

def _read_motive(path: Path, lines: list[str], up: Up | None, body: str | None,
                 every_body: bool = False) -> list[Recording]:
    rows = list(csv.reader(lines))
    info = dict(zip(rows[0][0::2], rows[0][1::2]))
    units_name = info.get("Length Units", "Meters").strip().lower()
    if units_name not in MOTIVE_UNITS_M:
        raise RecordingError(f"{path}, line 1: Length Units {info.get('Length Units')!r}, "
                             f"expected {', '.join(u.title() for u in MOTIVE_UNITS_M)}")
    scale = MOTIVE_UNITS_M[units_name]
    if len(rows) < 8 or any(rows[1]):
        raise RecordingError(f"{path}: expected Motive's header (line 2 empty, lines 3-7 "
                             "naming each column), found fewer lines or a non-empty line 2")
    types, names, fields, axes = rows[2], rows[3], rows[5], rows[6]
    if len(axes) < 2 or not axes[1].lower().startswith("time"):
        raise RecordingError(f"{path}, line 7: expected 'Frame,Time (Seconds),...'")
    candidates: dict[str, dict[str, int]] = {}
    for column, (kind, name, field, axis) in enumerate(zip(types, names, fields, axes)):
        if column < 2 or field != "Position" or kind not in ("Rigid Body", "Marker"):
            continue
        candidates.setdefault(name, {})[axis.lower()] = column
    complete = {name: cols for name, cols in candidates.items() if set(cols) >= set(AXES)}
    # Rigid bodies first: without --body, the first rigid body, else the first marker.
    kinds = {name: kind for kind, name in zip(types, names)}
    complete = dict(sorted(complete.items(), key=lambda item: kinds[item[0]] != "Rigid Body"))
    first = _pick_body(path, complete, body, "rigid body or marker with X, Y, Z positions")
    rigid = [name for name in complete if kinds[name] == "Rigid Body"]
    # Every one: the rigid bodies if there are any (their markers would repeat their
    # flights), else every marker.
    names = (rigid or list(complete)) if every_body else [first]
    data = [row for row in enumerate(rows[7:], start=8) if any(cell.strip() for cell in row[1])]
    recordings = []
    for name in names:
        cols = complete[name]
        times, positions = [], []
        for line_index, row in data:
            where = f"{path}, line {line_index}"
            if len(row) <= max(cols.values()):
                row = row + [""] * (max(cols.values()) + 1 - len(row))
            times.append(_number(row[1], where))
            positions.append([_number(row[cols[a]], where) * scale for a in AXES])
        recordings.append(Recording(
            f"{path} ({name})", np.asarray(times, float),
            np.asarray(positions, float).reshape(-1, 3), up or Up(1, 1.0),
            tuple(n for n in complete if n != name), up_declared=up is not None))
    return recordings


def _pick_body(path: Path, available: dict, body: str | None, what: str) -> str:
    if not available:
        raise RecordingError(f"{path}: no {what}")
    if body is None:
        return next(iter(available))
    if body not in available:
        raise RecordingError(f"{path}: no {body!r}; it has {', '.join(available)}")
    return body


# --- Qualisys TSV --------------------------------------------------------------------

_QUALISYS_KEYS = ("NO_OF_FRAMES", "NO_OF_CAMERAS", "NO_OF_MARKERS", "FREQUENCY")


def _read_qualisys(path: Path, lines: list[str], up: Up | None, body: str | None,
                   every_body: bool = False) -> list[Recording]:
    header: dict[str, list[str]] = {}
    index = 0
    while index < len(lines):
        cells = lines[index].split("\t")
        if not re.fullmatch(r"[A-Z][A-Z0-9_]*", cells[0]):
            break
        header[cells[0]] = cells[1:]
        index += 1
    if "MARKER_NAMES" not in header or "FREQUENCY" not in header:
        raise RecordingError(f"{path}: expected Qualisys header lines FREQUENCY and "
                             "MARKER_NAMES before the data")
    names = [n for n in header["MARKER_NAMES"] if n]
    frequency = _number(header["FREQUENCY"][0] if header["FREQUENCY"] else "",
                        f"{path}, FREQUENCY")
    if not frequency > 0:
        raise RecordingError(f"{path}: FREQUENCY {header['FREQUENCY']}, expected a rate in Hz")
    first = index
    timed = index < len(lines) and lines[index].split("\t")[0] == "Frame"
    if timed:
        first += 1
    first_name = _pick_body(path, dict.fromkeys(names), body, "marker in MARKER_NAMES")
    return [_qualisys_marker(path, lines, names, name, first, timed, frequency, up)
            for name in (names if every_body else [first_name])]


def _qualisys_marker(path: Path, lines: list[str], names: list[str], name: str, first: int,
                     timed: bool, frequency: float, up: Up | None) -> Recording:
    offset = (2 if timed else 0) + 3 * names.index(name)
    times, positions = [], []
    for line_index in range(first, len(lines)):
        line = lines[line_index]
        if not line.strip():
            continue
        cells = line.split("\t")
        where = f"{path}, line {line_index + 1}"
        if len(cells) < offset + 3:
            raise RecordingError(f"{where}: {len(cells)} columns, expected at least "
                                 f"{offset + 3} for marker {name!r}")
        xyz = [_number(c, where) for c in cells[offset:offset + 3]]
        if xyz == [0.0, 0.0, 0.0]:
            xyz = [math.nan] * 3  # QTM's "not seen"
        times.append(_number(cells[1], where) if timed else (len(times)) / frequency)
        positions.append([v * 0.001 for v in xyz])
    return Recording(f"{path} ({name})", np.asarray(times, float),
                     np.asarray(positions, float).reshape(-1, 3), up or Up(2, 1.0),
                     tuple(n for n in names if n != name), up_declared=up is not None)
