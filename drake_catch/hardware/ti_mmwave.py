"""The TI IWR1443 out-of-box demo's UART output: its packets, written and read back.

The xWR14xx "mmw" demo of mmWave SDK 1.x and 2.x (the SDKs that run on the IWR1443)
sends one packet a frame on its data UART (921600 baud), all little-endian:

- a 36-byte header: the magic word `02 01 04 03 06 05 08 07`, then seven uint32
  (version, totalPacketLen, platform 0xA1443, frameNumber, timeCpuCycles,
  numDetectedObj, numTLVs); no subFrameNumber on this chip;
- TLVs, each `{uint32 type, uint32 length}` with `length` the payload's bytes only;
  type 1, the detected points, is a descriptor `{uint16 numDetetedObj, uint16
  xyzQFormat}` then 12 bytes a point: `uint16 rangeIdx, int16 dopplerIdx, uint16
  peakVal, int16 x, int16 y, int16 z`, the coordinates in metres times 2^xyzQFormat;
- zero padding to a multiple of 32 bytes, counted in totalPacketLen.

Sources (docs/sources.md, "The IWR1443's UART output"): TI's SDK 2.1.0.4
`packages/ti/demo/io_interface/mmw_output.h`, `detected_obj.h` and
`xwr14xx/mmw/main.c`; the SDK 2.1 user guide, section 6.12. The packet carries no
velocity in m/s and no SNR: the radial velocity is the Doppler bin times the chirp's
velocity resolution, and peakVal is the cell's log-magnitude on the chip's own scale.
`MmwCodec` writes a simulated point's SNR into peakVal at `peak_db_per_count` and reads
it back so; a real device's peakVal needs that scale calibrated (a corner reflector at
a known range), or its SNR is only relative.
"""

from __future__ import annotations

import math
import struct
from dataclasses import dataclass

from drake_catch.contracts import RadarFrame, RadarPoint
from drake_catch.scenario import RadarConfig

MAGIC_WORD = bytes([0x02, 0x01, 0x04, 0x03, 0x06, 0x05, 0x08, 0x07])
PLATFORM_XWR14XX = 0xA1443
HEADER = struct.Struct("<8s7I")
TLV_HEADER = struct.Struct("<2I")
POINTS_DESCRIPTOR = struct.Struct("<2H")
POINT = struct.Struct("<HhHhhh")
TLV_DETECTED_POINTS = 1
SEGMENT_BYTES = 32
# The demo's R4F clock on the IWR1443 [Hz] (datasheet), which timeCpuCycles counts.
R4F_CLOCK_HZ = 200e6
# A packet longer than this is a corrupt length, not a frame (the demo's largest frame,
# 255 points with every TLV the GUI can ask for, is a few kB).
MAX_PACKET_BYTES = 65536
# The version the demo of SDK 2.1.0.4 writes (major << 24 | minor << 16 | bugfix << 8 |
# build).
SDK_VERSION = (2 << 24) | (1 << 16) | (0 << 8) | 4


class MmwFormatError(ValueError):
    """A packet that is not the xWR14xx demo's: which field, what it holds, what was due."""


@dataclass(frozen=True)
class MmwDetectedObject:
    """One detected point as the packet holds it, before any unit is applied."""

    range_idx: int
    doppler_idx: int
    peak_val: int
    x: int
    y: int
    z: int


@dataclass(frozen=True)
class MmwPacket:
    """One decoded packet: its header's counters and its detected points."""

    frame_number: int
    time_cpu_cycles: int
    xyz_q_format: int
    objects: tuple[MmwDetectedObject, ...]
    version: int = SDK_VERSION
    other_tlv_types: tuple[int, ...] = ()


def xyz_q_format(range_resolution_m: float) -> int:
    """The demo's Q format for x/y/z: ceil(log2(16 / range resolution)) (main.c)."""
    return math.ceil(math.log2(16.0 / abs(range_resolution_m)))


def _padded(length: int) -> int:
    return -(-length // SEGMENT_BYTES) * SEGMENT_BYTES


def encode_packet(packet: MmwPacket) -> bytes:
    """The bytes the demo sends for a packet: header, the points' TLV, padding."""
    tlvs = b""
    if packet.objects:
        if len(packet.objects) > 0xFFFF:
            raise MmwFormatError(f"{len(packet.objects)} points: the descriptor holds at most"
                                 " 65535")
        payload = POINTS_DESCRIPTOR.pack(len(packet.objects), packet.xyz_q_format) + b"".join(
            POINT.pack(o.range_idx, o.doppler_idx, o.peak_val, o.x, o.y, o.z)
            for o in packet.objects)
        tlvs = TLV_HEADER.pack(TLV_DETECTED_POINTS, len(payload)) + payload
    length = _padded(HEADER.size + len(tlvs))
    header = HEADER.pack(MAGIC_WORD, packet.version, length, PLATFORM_XWR14XX,
                         packet.frame_number, packet.time_cpu_cycles % 2**32,
                         len(packet.objects), 1 if tlvs else 0)
    return (header + tlvs).ljust(length, b"\0")


def decode_packet(data: bytes) -> MmwPacket:
    """One packet from its bytes (starting at the magic word), checked field by field."""
    if len(data) < HEADER.size:
        raise MmwFormatError(f"packet of {len(data)} bytes: the header alone is {HEADER.size}")
    (magic, version, total, platform, frame_number, cycles, n_objects,
     n_tlvs) = HEADER.unpack_from(data)
    if magic != MAGIC_WORD:
        raise MmwFormatError(f"magic word {magic.hex(' ')}: expected {MAGIC_WORD.hex(' ')}")
    if platform != PLATFORM_XWR14XX:
        raise MmwFormatError(f"platform {platform:#x}: expected {PLATFORM_XWR14XX:#x} (an"
                             " xWR14xx demo of SDK 1.x or 2.x)")
    if total % SEGMENT_BYTES or not HEADER.size <= total <= MAX_PACKET_BYTES:
        raise MmwFormatError(f"totalPacketLen {total}: expected a multiple of {SEGMENT_BYTES}"
                             f" from {HEADER.size} to {MAX_PACKET_BYTES}")
    if len(data) < total:
        raise MmwFormatError(f"packet of {len(data)} bytes: its header says {total}")
    offset, objects, q_format, others = HEADER.size, (), 0, []
    for i in range(n_tlvs):
        if offset + TLV_HEADER.size > total:
            raise MmwFormatError(f"TLV {i + 1} of {n_tlvs} starts at byte {offset}, past the"
                                 f" packet's {total}")
        tlv_type, length = TLV_HEADER.unpack_from(data, offset)
        start, offset = offset + TLV_HEADER.size, offset + TLV_HEADER.size + length
        if offset > total:
            raise MmwFormatError(f"TLV {i + 1} (type {tlv_type}) of {length} bytes ends at byte"
                                 f" {offset}, past the packet's {total}")
        if tlv_type != TLV_DETECTED_POINTS:
            others.append(tlv_type)
            continue
        count, q_format = POINTS_DESCRIPTOR.unpack_from(data, start)
        if length != POINTS_DESCRIPTOR.size + POINT.size * count:
            raise MmwFormatError(f"detected-points TLV of {length} bytes for {count} points:"
                                 f" expected {POINTS_DESCRIPTOR.size + POINT.size * count}")
        objects = tuple(MmwDetectedObject(*POINT.unpack_from(
            data, start + POINTS_DESCRIPTOR.size + POINT.size * k)) for k in range(count))
    if len(objects) != n_objects:
        raise MmwFormatError(f"numDetectedObj {n_objects} in the header, {len(objects)} points"
                             " in the TLVs")
    return MmwPacket(frame_number=frame_number, time_cpu_cycles=cycles, xyz_q_format=q_format,
                     objects=objects, version=version, other_tlv_types=tuple(others))


class MmwStreamParser:
    """Packets out of the UART's byte stream: finds each magic word, skips what is not one.

    Bytes arrive in pieces of any size (`feed`); a packet is returned once all of it is
    in. A corrupt packet (a bad field after a magic word) is counted in `rejected`, with
    its error in `last_error`, and the search goes on from the next byte, as a serial
    line's noise requires.
    """

    def __init__(self):
        self._buffer = bytearray()
        self.rejected = 0
        self.skipped_bytes = 0
        self.last_error = ""

    def feed(self, data: bytes) -> list[MmwPacket]:
        self._buffer += data
        packets = []
        while True:
            start = self._buffer.find(MAGIC_WORD)
            if start < 0:
                keep = len(MAGIC_WORD) - 1  # a magic word may straddle two pieces
                self.skipped_bytes += max(0, len(self._buffer) - keep)
                del self._buffer[:max(0, len(self._buffer) - keep)]
                return packets
            self.skipped_bytes += start
            del self._buffer[:start]
            if len(self._buffer) < HEADER.size:
                return packets
            total = HEADER.unpack_from(self._buffer)[2]
            if total % SEGMENT_BYTES or not HEADER.size <= total <= MAX_PACKET_BYTES:
                self._reject(f"totalPacketLen {total}")
                continue
            if len(self._buffer) < total:
                return packets
            try:
                packets.append(decode_packet(bytes(self._buffer[:total])))
            except MmwFormatError as error:
                self._reject(str(error))
                continue
            del self._buffer[:total]

    def _reject(self, error: str) -> None:
        self.rejected += 1
        self.last_error = error
        self.skipped_bytes += 1
        del self._buffer[:1]


@dataclass(frozen=True)
class MmwCodec:
    """Between the radar model's frames and the demo's packets, in one chirp configuration.

    The bins come from the configuration (`RadarConfig`: range and velocity resolution);
    x/y/z keep 2^-Q m (Q from the range resolution, as the demo sets it), the radial
    velocity its Doppler bin, the SNR `peak_db_per_count`.
    """

    config: RadarConfig
    peak_db_per_count: float = 0.01

    @property
    def q_format(self) -> int:
        return xyz_q_format(self.config.range_resolution_m)

    def packet(self, frame: RadarFrame, cpu_cycles: int | None = None) -> MmwPacket:
        """A simulated frame as the demo would send it (its capture time in the cycles)."""
        c, scale = self.config, 2 ** self.q_format
        objects = []
        for p in frame.points:
            r = math.sqrt(p.x_m ** 2 + p.y_m ** 2 + p.z_m ** 2)
            objects.append(MmwDetectedObject(
                range_idx=_clamp(round(r / c.range_resolution_m), 0, 0xFFFF),
                doppler_idx=_clamp(round(p.radial_velocity_m_s / c.velocity_resolution_m_s),
                                   -0x8000, 0x7FFF),
                peak_val=_clamp(round(p.snr_db / self.peak_db_per_count), 0, 0xFFFF),
                x=_coordinate(p.x_m, scale), y=_coordinate(p.y_m, scale),
                z=_coordinate(p.z_m, scale)))
        cycles = (round(frame.capture_time_s * R4F_CLOCK_HZ) if cpu_cycles is None
                  else cpu_cycles)
        return MmwPacket(frame_number=max(frame.index, 0), time_cpu_cycles=cycles % 2**32,
                         xyz_q_format=self.q_format, objects=tuple(objects))

    def encode(self, frame: RadarFrame) -> bytes:
        return encode_packet(self.packet(frame))

    def frame(self, packet: MmwPacket, capture_time_s: float) -> RadarFrame:
        """A packet as the radar model's frame, captured when the host says it was."""
        c, scale = self.config, 2.0 ** packet.xyz_q_format
        return RadarFrame(capture_time_s=capture_time_s, index=packet.frame_number,
                          points=tuple(RadarPoint(
                              x_m=o.x / scale, y_m=o.y / scale, z_m=o.z / scale,
                              radial_velocity_m_s=o.doppler_idx * c.velocity_resolution_m_s,
                              snr_db=o.peak_val * self.peak_db_per_count)
                              for o in packet.objects))


def _clamp(value: int, low: int, high: int) -> int:
    return max(low, min(high, value))


def _coordinate(value_m: float, scale: float) -> int:
    """A coordinate in the demo's Q format, rounded half away from zero as data_path.c does."""
    q = math.copysign(math.floor(abs(value_m) * scale + 0.5), value_m)
    return _clamp(int(q), -0x8000, 0x7FFF)
