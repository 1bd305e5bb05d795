"""Which files filament_lab_bags.reader reads through their index (in log-time order) and which in
file
order: a summary that does not describe its file is not trusted (an outside read found a
valid bag refused, and damaged chunk indexes that lost half a bag or read a chunk twice)."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pytest
from filament_lab_bags.reader import BagFrames
from support import REFERENCE

GROWTH = REFERENCE / "growth.mcap"


def _rewrite(dst: Path, *, order=list, shift_ns: int = 0, **options) -> Path:
    """growth.mcap written again by mcap's own Writer (4 kB chunks unless ``options`` say
    otherwise), its messages in ``order``, their log times later by ``shift_ns``."""
    from mcap.reader import make_reader
    from mcap.writer import Writer

    with GROWTH.open("rb") as f:
        messages = list(make_reader(f).iter_messages(log_time_order=False))
    with dst.open("wb") as f:
        writer = Writer(f, **{"chunk_size": 4096, **options})
        writer.start(profile="ros2", library="test")
        schemas: dict[str, int] = {}
        channels: dict[str, int] = {}
        for schema, channel, message in order(messages):
            if schema.name not in schemas:
                schemas[schema.name] = writer.register_schema(schema.name, schema.encoding,
                                                              schema.data)
            if channel.topic not in channels:
                channels[channel.topic] = writer.register_channel(
                    channel.topic, channel.message_encoding, schemas[schema.name],
                    dict(channel.metadata))
            writer.add_message(channels[channel.topic], message.log_time + shift_ns,
                               message.data, message.publish_time, message.sequence)
        writer.finish()
    return dst


def _summary_records(data: bytes, opcode: int) -> list[int]:
    """Offsets of the records of ``opcode`` in a file's summary section (0x08 ChunkIndex,
    0x0B Statistics)."""
    footer = len(data) - 8 - 29
    pos = struct.unpack_from("<Q", data, footer + 9)[0]
    found = []
    while pos < footer:
        if data[pos] == opcode:
            found.append(pos)
        pos += 9 + struct.unpack_from("<Q", data, pos + 1)[0]
    return found


def _chunk_indexes(data: bytes) -> list[int]:
    return _summary_records(data, 0x08)


def _patched(src: Path, dst: Path, offset: int, value: bytes) -> Path:
    data = bytearray(src.read_bytes())
    data[offset:offset + len(value)] = value
    dst.write_bytes(bytes(data))
    return dst


@pytest.fixture(scope="module")
def growth_frames():
    return list(BagFrames(GROWTH))


def _assert_frames_of_growth(bag: Path, want: list) -> None:
    frames = BagFrames(bag)
    got = list(frames)
    assert frames.warning is None and frames.pairing_warnings() == []
    assert [f.stamp_ns for f in got] == [f.stamp_ns for f in want]
    assert all(np.array_equal(a.tracers, b.tracers) and np.array_equal(a.beads, b.beads)
               for a, b in zip(got, want))


def test_a_summary_without_its_schemas_and_channels_is_read_in_file_order(tmp_path,
                                                                           growth_frames):
    """mcap's Writer(repeat_schemas=False, repeat_channels=False), as Go and C++ writers
    can: the index names channels the summary does not hold (it was refused as torn)."""
    bag = _rewrite(tmp_path / "b.mcap", repeat_schemas=False, repeat_channels=False)
    _assert_frames_of_growth(bag, growth_frames)


@pytest.mark.parametrize("damage", ["offset past the end", "offset of another chunk",
                                    "start time late", "first offset past the end"])
def test_a_damaged_chunk_index_falls_back_to_file_order(tmp_path, growth_frames, damage):
    """No summary CRC (this project's recorder writes none): the chunk records themselves
    are checked against their index. Read through it, an offset past the end lost 120 of
    the 240 frames, another chunk's offset read that chunk twice, a late start time put a
    chunk out of place."""
    src = _rewrite(tmp_path / "src.mcap", enable_crcs=False)
    data = src.read_bytes()
    indexes = _chunk_indexes(data)
    index = indexes[0] if damage.startswith("first") else indexes[len(indexes) // 2]
    offset, value = {
        "offset past the end": (index + 25, struct.pack("<Q", len(data) + 10)),
        "first offset past the end": (index + 25, struct.pack("<Q", len(data) + 10)),
        "offset of another chunk": (index + 25, data[indexes[-1] + 25:indexes[-1] + 33]),
        "start time late": (index + 9, struct.pack("<Q", 10**12)),
    }[damage]
    _assert_frames_of_growth(_patched(src, tmp_path / "b.mcap", offset, value), growth_frames)


def test_a_summary_whose_crc_fails_is_not_used(tmp_path, growth_frames):
    """mcap's Writer computes the summary's CRC: a message count changed in its statistics
    fails it, and the file is read in file order, whole and without a warning. (Believed,
    the count would say messages were lost.)"""
    src = _rewrite(tmp_path / "src.mcap")
    data = src.read_bytes()
    statistics = _summary_records(data, 0x0B)[0]
    assert struct.unpack_from("<Q", data, statistics + 9)[0] == 721
    _assert_frames_of_growth(_patched(src, tmp_path / "b.mcap", statistics + 9,
                                      struct.pack("<Q", 722)), growth_frames)


def test_messages_lost_inside_a_chunk_are_said(tmp_path):
    """A message that declares a length past its chunk swallows the rest of the chunk
    without an error from mcap: the statistics' message count tells (it was silent)."""
    from mcap.writer import CompressionType

    src = _rewrite(tmp_path / "src.mcap", chunk_size=20000, compression=CompressionType.NONE,
                   enable_crcs=False)
    data = src.read_bytes()
    chunk = struct.unpack_from("<Q", data, _chunk_indexes(data)[2] + 25)[0]
    pos = chunk + 9 + 40  # the chunk's first record: past its opcode, length and fields
    while data[pos] != 0x05:  # the first message
        pos += 9 + struct.unpack_from("<Q", data, pos + 1)[0]
    bag = _patched(src, tmp_path / "b.mcap", pos + 1, struct.pack("<Q", 2**62))
    frames = BagFrames(bag)
    n = sum(1 for _ in frames)
    assert frames.warning is not None and frames.warning.startswith(
        "b.mcap is damaged (")
    assert "of the 721 messages its statistics count could be read" in frames.warning
    assert frames.warning.endswith(f"; {n} frames were read") and n < 240


def test_two_indexes_of_one_chunk_are_not_read_through(tmp_path, growth_frames):
    """No summary CRC: chunk index m overwritten by a copy of index m − 1 (records of one
    size, both chunks holding /chain and /tracers). Each index on its own describes a real
    chunk, and the message count still adds up if the two chunks hold as many messages; only
    the overlap tells, and read through it chunk m − 1 would come twice and chunk m never."""
    src = _rewrite(tmp_path / "src.mcap", enable_crcs=False)
    data = src.read_bytes()
    indexes = _chunk_indexes(data)
    m = len(indexes) // 2
    size = [9 + struct.unpack_from("<Q", data, i + 1)[0] for i in (indexes[m - 1], indexes[m])]
    assert size[0] == size[1]
    copy = data[indexes[m - 1]:indexes[m - 1] + size[0]]
    _assert_frames_of_growth(_patched(src, tmp_path / "b.mcap", indexes[m], copy),
                             growth_frames)


def test_one_lost_message_is_said(tmp_path):
    """No summary CRC, and statistics that count one message more than the file holds: one
    message lost is a damaged file too, and said as such."""
    src = _rewrite(tmp_path / "src.mcap", enable_crcs=False)
    data = src.read_bytes()
    statistics = _summary_records(data, 0x0B)[0]
    bag = _patched(src, tmp_path / "b.mcap", statistics + 9, struct.pack("<Q", 722))
    frames = BagFrames(bag)
    n = sum(1 for _ in frames)
    assert n == 240
    assert frames.warning == ("b.mcap is damaged (721 of the 722 messages its statistics count "
                              "could be read: a record inside a chunk does not decode); 240 "
                              "frames were read")


def test_a_bag_written_topic_by_topic_is_read_in_time_order(tmp_path, growth_frames):
    """Every /chain first, then every /tracers (a merge of two recordings): through its index
    the frames come in log-time order and pair as recorded; read in file order, each /chain
    would wait for a /tracers that comes only after all of them."""
    def by_topic(messages):
        return sorted(messages, key=lambda m: (m[1].topic != "/arena", m[1].topic))

    # Log times off whole tenths of a second (the recorder's): each byte of the index's times
    # matters when they are checked against the chunks.
    _assert_frames_of_growth(_rewrite(tmp_path / "b.mcap", order=by_topic, shift_ns=12345),
                             growth_frames)
