"""The IWR1443's data UART as a source of radar frames: a live serial port or a recording.

A recording is the byte stream itself, exactly as the demo sends it (`write_recording`
makes one from simulated frames), so a lab can capture its radar with any serial tool
(`cat /dev/ttyACM1 > throw.mmw`) and replay it here. Frames are stamped by the host as
each packet is complete (a live port) or from the packet's frame number at the radar's
frame rate (a recording), the packet itself carrying only the chip's cycle counter.
A live port needs pyserial (`pip install 'drake-catch[radar]'`).
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Iterator
from pathlib import Path

from drake_catch.contracts import RadarFrame
from drake_catch.hardware.ti_mmwave import MmwCodec, MmwStreamParser
from drake_catch.scenario import RadarConfig

# The demo's data UART (TI SDK 2.1 main.c: loggingBaudRate).
DATA_BAUD = 921600
RECORDING_SUFFIX = ".mmw"


class RadarSourceError(RuntimeError):
    """A port or recording that cannot serve as the IWR1443: which, and why."""


def write_recording(path: Path, frames: Iterable[RadarFrame], config: RadarConfig) -> int:
    """The demo's byte stream for simulated frames, written atomically; returns the count."""
    path = Path(path)
    if path.suffix != RECORDING_SUFFIX:
        raise RadarSourceError(f"{path}: a radar recording ends in {RECORDING_SUFFIX}")
    codec = MmwCodec(config)
    data = [codec.encode(frame) for frame in frames]
    partial = path.with_name(path.name + ".partial")
    partial.write_bytes(b"".join(data))
    partial.replace(path)
    return len(data)


def recorded_frames(path: Path, config: RadarConfig, chunk_bytes: int = 4096
                    ) -> Iterator[RadarFrame]:
    """The frames of a recorded byte stream, each at its frame number over the frame rate."""
    path = Path(path)
    if not path.is_file():
        raise RadarSourceError(f"{path}: no such radar recording")
    codec, parser = MmwCodec(config), MmwStreamParser()
    with path.open("rb") as stream:
        while chunk := stream.read(chunk_bytes):
            for packet in parser.feed(chunk):
                yield codec.frame(packet, packet.frame_number / config.fps)


def stream_frames(read, config: RadarConfig, clock=time.monotonic) -> Iterator[RadarFrame]:
    """Frames from a byte source as they complete, stamped by `clock` [s].

    `read()` returns the bytes that have arrived (b"" while none have; None when the
    source has closed).
    """
    codec, parser = MmwCodec(config), MmwStreamParser()
    while (data := read()) is not None:
        now = clock()
        for packet in parser.feed(data):
            yield codec.frame(packet, now)


def serial_frames(port: str, config: RadarConfig, baud: int = DATA_BAUD,
                  clock=time.monotonic) -> Iterator[RadarFrame]:
    """Frames from the radar's data port (a device path or a pyserial URL) as they arrive."""
    try:
        import serial
    except ImportError as error:
        raise RadarSourceError("a live IWR1443 needs pyserial: pip install"
                               " 'drake-catch[radar]'") from error
    try:
        line = serial.serial_for_url(port, baud, timeout=0.1)
    except (serial.SerialException, ValueError) as error:
        raise RadarSourceError(f"{port}: {error}") from error
    with line:
        yield from stream_frames(lambda: line.read(line.in_waiting or 1) if line.is_open
                                 else None, config, clock)
