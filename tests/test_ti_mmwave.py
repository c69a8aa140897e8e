"""The IWR1443 demo's UART packets: a packet laid out by hand from TI's headers, the
radar model's frames through the codec and back, the stream parser, bad packets."""

import math
import struct

import numpy as np
import pytest

from drake_catch.contracts import RadarFrame, RadarPoint
from drake_catch.hardware.ti_mmwave import (
    MmwCodec,
    MmwDetectedObject,
    MmwFormatError,
    MmwPacket,
    MmwStreamParser,
    decode_packet,
    encode_packet,
    xyz_q_format,
)
from drake_catch.scenario import RadarConfig
from tests.radar_frames import simulated_frames

CONFIG = RadarConfig()


def hand_made_packet() -> bytes:
    """Two points and a stats TLV, laid out field by field as mmw_output.h has them."""
    points = struct.pack("<HH", 2, 7) + struct.pack(
        "<HhHhhh", 30, -5, 900, 128, 384, -64) + struct.pack("<HhHhhh", 41, 0, 1200, 0, 512, 0)
    stats = struct.pack("<6I", 1, 2, 3, 4, 5, 6)
    tlvs = struct.pack("<II", 1, len(points)) + points + struct.pack("<II", 6, 24) + stats
    body = 36 + len(tlvs)
    total = 32 * math.ceil(body / 32)
    header = bytes([2, 1, 4, 3, 6, 5, 8, 7]) + struct.pack(
        "<7I", 0x02010004, total, 0xA1443, 77, 123456, 2, 2)
    return header + tlvs + b"\xaa" * (total - body)  # the pad's bytes are not zeroed


def test_a_hand_made_packet_decodes_to_its_fields():
    data = hand_made_packet()
    assert len(data) % 32 == 0
    packet = decode_packet(data)
    assert packet.frame_number == 77 and packet.time_cpu_cycles == 123456
    assert packet.xyz_q_format == 7 and packet.other_tlv_types == (6,)
    assert packet.objects == (MmwDetectedObject(30, -5, 900, 128, 384, -64),
                              MmwDetectedObject(41, 0, 1200, 0, 512, 0))
    frame = MmwCodec(CONFIG).frame(packet, capture_time_s=2.5)
    first = frame.points[0]
    # Q7: 128 / 2^7 = 1 m; the Doppler bin times the chirp's resolution.
    assert (first.x_m, first.y_m, first.z_m) == (1.0, 3.0, -0.5)
    assert first.radial_velocity_m_s == pytest.approx(-5 * CONFIG.velocity_resolution_m_s)
    assert frame.capture_time_s == 2.5 and frame.index == 77


def test_the_q_format_follows_the_range_resolution_as_the_demo_sets_it():
    # ceil(log2(16 / 0.098)) = ceil(7.35) = 8; a 4.4 cm resolution: ceil(8.5) = 9.
    assert xyz_q_format(CONFIG.range_resolution_m) == 8
    assert xyz_q_format(0.044) == 9


def test_an_empty_frame_sends_a_header_only_packet():
    data = MmwCodec(CONFIG).encode(RadarFrame(1.0, 30, ()))
    assert len(data) == 64  # 36 bytes padded to two segments
    packet = decode_packet(data)
    assert packet.objects == () and packet.frame_number == 30


def test_the_radar_models_frames_come_back_through_the_packets():
    codec = MmwCodec(CONFIG)
    half_q = 0.5 / 2 ** codec.q_format
    frames = simulated_frames()
    assert sum(len(f.points) for f in frames) > 20  # clutter, ghosts and the target
    for frame in frames:
        back = codec.frame(decode_packet(codec.encode(frame)), frame.capture_time_s)
        assert back.index == frame.index and len(back.points) == len(frame.points)
        for mine, theirs in zip(frame.points, back.points):
            for a, b in ((mine.x_m, theirs.x_m), (mine.y_m, theirs.y_m), (mine.z_m, theirs.z_m)):
                assert abs(a - b) <= half_q + 1e-12
            # On the Doppler grid it is exact; aliased into +-v_max (not a whole number of
            # bins in this configuration) within half a bin.
            assert abs(mine.radial_velocity_m_s - theirs.radial_velocity_m_s) <= (
                0.5 * CONFIG.velocity_resolution_m_s + 1e-9)
            assert theirs.snr_db == pytest.approx(mine.snr_db, abs=0.005)
            assert theirs.source == ""  # the device does not say what made a point


def test_on_grid_velocities_are_exact():
    codec = MmwCodec(CONFIG)
    v = [k * CONFIG.velocity_resolution_m_s for k in range(-15, 16)]
    frame = RadarFrame(0.1, 3, tuple(RadarPoint(0.0, 4.0, 0.0, vk, 20.0) for vk in v))
    back = codec.frame(decode_packet(codec.encode(frame)), 0.1)
    assert [p.radial_velocity_m_s for p in back.points] == v


def test_packets_round_trip_field_for_field():
    packet = MmwPacket(frame_number=2**31, time_cpu_cycles=2**32 - 1, xyz_q_format=8,
                       objects=tuple(MmwDetectedObject(k, -k, 10 * k, -32768, 32767, k)
                                     for k in range(40)))
    assert decode_packet(encode_packet(packet)) == packet


def test_the_stream_parser_finds_packets_in_noise_and_pieces():
    codec = MmwCodec(CONFIG)
    frames = simulated_frames(6)
    noise = b"\x07\x08 line noise \x02\x01"  # ends on the magic word's first two bytes
    stream = b"".join(noise + codec.encode(f) for f in frames)
    rng = np.random.default_rng(5)
    parser, packets, at = MmwStreamParser(), [], 0
    while at < len(stream):
        size = int(rng.integers(1, 90))
        packets += parser.feed(stream[at:at + size])
        at += size
    assert [p.frame_number for p in packets] == [f.index for f in frames]
    assert [len(p.objects) for p in packets] == [len(f.points) for f in frames]
    assert parser.rejected == 0 and parser.skipped_bytes == 6 * len(noise)


def test_the_stream_parser_skips_a_corrupt_packet_and_keeps_the_next():
    codec = MmwCodec(CONFIG)
    frames = simulated_frames(3)
    corrupt = bytearray(codec.encode(frames[1]))
    corrupt[16:20] = struct.pack("<I", 0x6843)  # another chip's platform
    parser = MmwStreamParser()
    packets = parser.feed(codec.encode(frames[0]) + bytes(corrupt) + codec.encode(frames[2]))
    assert [p.frame_number for p in packets] == [frames[0].index, frames[2].index]
    assert parser.rejected == 1 and "platform 0x6843" in parser.last_error


@pytest.mark.parametrize(("offset", "value", "message"), [
    (0, b"\x00" * 8, "magic word"),
    (16, struct.pack("<I", 0x16), "platform 0x16: expected 0xa1443"),
    (12, struct.pack("<I", 100), "totalPacketLen 100: expected a multiple of 32"),
    (28, struct.pack("<I", 3), "numDetectedObj 3 in the header, 2 points"),
    (40, struct.pack("<I", 4000), "TLV 1 (type 1) of 4000 bytes"),
    (44, struct.pack("<H", 9), "detected-points TLV of 28 bytes for 9 points"),
])
def test_bad_packets_are_refused_naming_the_field(offset, value, message):
    data = bytearray(hand_made_packet())
    data[offset:offset + len(value)] = value
    with pytest.raises(MmwFormatError, match=message.replace("(", r"\(").replace(")", r"\)")):
        decode_packet(bytes(data))


def test_a_truncated_packet_is_refused():
    with pytest.raises(MmwFormatError, match="packet of 20 bytes"):
        decode_packet(hand_made_packet()[:20])
    with pytest.raises(MmwFormatError, match="its header says 128"):
        decode_packet(hand_made_packet()[:70])


def test_a_radar_recording_replays_the_simulated_frames(tmp_path):
    from drake_catch.hardware.iwr1443 import recorded_frames, write_recording

    frames = simulated_frames(8)
    path = tmp_path / "throw.mmw"
    assert write_recording(path, frames, CONFIG) == 8
    back = list(recorded_frames(path, CONFIG, chunk_bytes=100))
    assert [f.index for f in back] == [f.index for f in frames]
    for mine, theirs in zip(frames, back):
        assert theirs.capture_time_s == pytest.approx(mine.capture_time_s, abs=1e-12)
        assert len(theirs.points) == len(mine.points)


def test_a_byte_source_gives_frames_stamped_by_the_host_clock():
    from drake_catch.hardware.iwr1443 import stream_frames

    codec = MmwCodec(CONFIG)
    data = b"".join(codec.encode(f) for f in simulated_frames(3))
    pieces = [data[k:k + 50] for k in range(0, len(data), 50)] + [b"", None]
    times = iter(range(1000))
    frames = list(stream_frames(lambda: pieces.pop(0), CONFIG, clock=lambda: next(times)))
    assert [f.index for f in frames] == [0, 1, 2]
    # Each frame carries the time its last piece arrived, not the chip's cycle count.
    assert all(isinstance(f.capture_time_s, int) for f in frames)
    assert frames[0].capture_time_s < frames[1].capture_time_s < frames[2].capture_time_s


@pytest.mark.needs("serial")
def test_a_serial_port_that_does_not_exist_is_named():
    from drake_catch.hardware.iwr1443 import RadarSourceError, serial_frames

    with pytest.raises(RadarSourceError, match="/dev/no-such-radar"):
        next(serial_frames("/dev/no-such-radar", CONFIG))


def test_bad_radar_recordings_are_refused(tmp_path):
    from drake_catch.hardware.iwr1443 import RadarSourceError, recorded_frames, write_recording

    with pytest.raises(RadarSourceError, match="ends in .mmw"):
        write_recording(tmp_path / "throw.bin", simulated_frames(1), CONFIG)
    with pytest.raises(RadarSourceError, match="no such radar recording"):
        next(recorded_frames(tmp_path / "missing.mmw", CONFIG))
