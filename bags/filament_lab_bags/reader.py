"""Streaming reader of contract bags: rosbag2 MCAP directories and bare ``.mcap`` files.

A file with an index (a summary with chunk indexes: every file closed by rosbag2, by this
project's recorder or by the mcap writers) is read in log-time order through mcap's
:class:`~mcap.reader.SeekingReader`, so a bag written topic by topic, or merged from two, gives
the frames it recorded; chunks are decompressed as their time comes, so memory follows the
overlap of chunks in time, not the bag's length. A file without one, or whose index does not
describe it (:func:`_indexed`), is streamed in file order with
:class:`~mcap.stream_reader.StreamReader`: a bag cut short by a crash (no footer, a torn
chunk, no metadata.yaml) is read as far as it is readable and :attr:`BagFrames.warning` says how
much that was. PoseArrays are decoded through the numpy fast path of :mod:`filament_lab_bags.cdr`.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from pathlib import Path
from typing import IO, cast

from mcap.reader import SeekingReader
from mcap.stream_reader import Channel, Message, Schema, StreamReader
from mcap.summary import Summary

from . import cdr
from .contract import (
    ARENA_TOPIC,
    CHAIN_TOPIC,
    FRAME_ID,
    STRING,
    TRACERS_TOPIC,
    Arena,
    channel_problem,
)
from .errors import BagError, ContractError, FilamentLabError
from .frames import Frame, FrameAssembler

_MCAP_MAGIC = b"\x89MCAP"
_CHUNK_OPCODE = 0x06
_FOOTER_RECORD = 1 + 8 + 8 + 8 + 4  # opcode, length, summary_start, summary_offset_start, crc
_END_MAGIC_SIZE = 8  # b"\x89MCAP0\r\n" after the footer


def torn(err: BaseException) -> str:
    """What a read that failed past an MCAP file's start says about the file, in words."""
    from mcap.exceptions import EndOfFile

    if isinstance(err, DamagedFile):
        return str(err)
    return "it ends mid-record" if isinstance(err, EndOfFile) else "a record does not decode"


def bag_files(path: Path | str) -> list[Path]:
    """The MCAP files of a bag: the file itself, or those of a rosbag2 directory in order.

    Raises:
        BagError: The path is missing or holds no MCAP data.
    """
    path = Path(path)
    if not path.exists():
        raise BagError(f"{path}: no such file or directory")
    if path.is_dir():
        files = _files_from_metadata(path) or sorted(path.glob("*.mcap"))
        if not files:
            raise BagError(f"{path}: not a bag (no .mcap file in the directory)")
    else:
        files = [path]
    for file in files:
        with file.open("rb") as stream:
            if stream.read(5) != _MCAP_MAGIC:
                raise BagError(f"{file}: not an MCAP file")
    return files


def _files_from_metadata(path: Path) -> list[Path]:
    meta = path / "metadata.yaml"
    if not meta.is_file():
        return []
    import yaml

    try:  # a damaged metadata.yaml (binary, cut, other keys): the .mcap files are globbed
        info = yaml.safe_load(meta.read_text(encoding="utf-8")) or {}
        names = info["rosbag2_bagfile_information"]["relative_file_paths"]
    except (yaml.YAMLError, KeyError, TypeError, UnicodeDecodeError, RecursionError):
        return []
    if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
        return []
    inside = path.resolve()
    for name in names:  # rosbag2 writes names in the bag's folder; others are not its files
        try:
            outside = inside not in (path / name).resolve().parents
        except (OSError, ValueError):  # a NUL byte, a loop of links
            outside = True
        if outside:
            raise BagError(f"{meta}: relative_file_paths names {name!r}, not a file in the bag")
    return [path / name for name in names if (path / name).is_file()]


class _CountingStream:
    """File wrapper that reports how many bytes have been read (for progress and warnings)."""

    def __init__(self, raw: IO[bytes], on_read: Callable[[int], None]) -> None:
        self._raw = raw
        self._on_read = on_read

    def read(self, size: int = -1) -> bytes:
        data = self._raw.read(size)
        self._on_read(len(data))
        return data

    def readable(self) -> bool:
        return True

    def seekable(self) -> bool:
        return True

    def seek(self, offset: int, whence: int = 0) -> int:
        return self._raw.seek(offset, whence)

    def tell(self) -> int:
        return self._raw.tell()


class DamagedFile(Exception):
    """A closed file that gave fewer messages than its own statistics count."""


def _indexed(stream: IO[bytes]) -> SeekingReader | None:
    """A seeking reader of the file if its summary is whole and indexes every chunk that
    is really there; None (the file is streamed in file order instead) for a torn or
    unchunked file, or one whose summary does not describe it."""
    reader = SeekingReader(stream, record_size_limit=None)
    try:
        summary = reader.get_summary()  # kept by the reader for iter_messages
        whole = summary is not None and bool(summary.chunk_indexes) \
            and _summary_crc_holds(stream) and _chunks_are_indexed(stream, summary)
    except Exception:  # noqa: BLE001 - no readable footer or summary: stream the file
        return None
    return reader if whole else None


def _summary_crc_holds(stream: IO[bytes]) -> bool:
    """The footer's CRC of the summary section, where the writer computed one (0: none)."""
    import zlib

    stream.seek(-(_FOOTER_RECORD + _END_MAGIC_SIZE), 2)
    footer = stream.read(_FOOTER_RECORD)
    summary_start = int.from_bytes(footer[9:17], "little")
    crc = int.from_bytes(footer[25:29], "little")
    if crc == 0:
        return True
    end = stream.tell() - 4  # up to and with summary_offset_start
    stream.seek(summary_start)
    return zlib.crc32(stream.read(end - summary_start)) == crc


def _chunks_are_indexed(stream: IO[bytes], summary: Summary) -> bool:
    """Every chunk index points at a chunk record of its own length and times, one after
    the other, and names only channels the summary holds (a summary written without its
    schemas and channels, or damaged, is not used)."""
    end = 0
    for index in sorted(summary.chunk_indexes, key=lambda i: i.chunk_start_offset):
        if index.chunk_start_offset < end:
            return False
        stream.seek(index.chunk_start_offset)
        head = stream.read(25)  # opcode, record length, message start and end times
        if len(head) < 25 or head[0] != _CHUNK_OPCODE \
                or int.from_bytes(head[1:9], "little") + 9 != index.chunk_length \
                or int.from_bytes(head[9:17], "little") != index.message_start_time \
                or int.from_bytes(head[17:25], "little") != index.message_end_time:
            return False
        end = index.chunk_start_offset + index.chunk_length
        if not set(index.message_index_offsets) <= set(summary.channels):
            return False
    return all(c.schema_id == 0 or c.schema_id in summary.schemas
               for c in summary.channels.values())


def file_records(stream: IO[bytes]) -> Iterator[object]:
    """The records of one MCAP file that readers use, as ``ros2 bag play`` orders them.

    A file with a whole index yields its schemas and channels, then its messages in
    log-time order; one without (torn, unchunked, a summary that does not describe the
    file) yields every record in file order. Raises whatever mcap raises at a tear or a
    damaged record (see :func:`torn`), and :class:`DamagedFile` after the last message of
    an indexed file that gave fewer than its statistics count.
    """
    indexed = _indexed(stream)
    stream.seek(0)
    if indexed is None:
        yield from StreamReader(stream, record_size_limit=None).records
        return
    summary = indexed.get_summary()
    assert summary is not None  # _indexed returns only readers with one
    yield from summary.schemas.values()
    yield from summary.channels.values()
    count = 0
    for _, _, message in indexed.iter_messages(log_time_order=True):
        count += 1
        yield message
    counted = summary.statistics.message_count if summary.statistics else count
    if count < counted:
        raise DamagedFile(f"{count} of the {counted} messages its statistics count could be "
                          "read: a record inside a chunk does not decode")


class BagFrames:
    """Iterate the :class:`~filament_lab_bags.frames.Frame` objects of a contract bag, in stamp
    order.

    :attr:`arena` is set before the first frame is yielded (frames that precede /arena in the
    file are held until it arrives).

    Args:
        path: rosbag2 directory or ``.mcap`` file.
        on_bytes: Called with the number of bytes read, for progress bars.
    """

    def __init__(self, path: Path | str, *, on_bytes: Callable[[int], None] | None = None) -> None:
        self.path = Path(path)
        self.files = bag_files(self.path)
        self.total_bytes = sum(f.stat().st_size for f in self.files)
        self.bytes_read = 0
        self.arena: Arena | None = None
        self.n_frames = 0
        self.warning: str | None = None
        self.foreign_frame_ids: set[str] = set()
        self.on_bytes = on_bytes
        self._seen = {CHAIN_TOPIC: 0, TRACERS_TOPIC: 0}
        self._assembler: FrameAssembler | None = None
        self._damage: tuple[str, BaseException] | None = None

    def _count(self, n: int) -> None:
        n = min(n, self.total_bytes - self.bytes_read)  # the index is read besides the chunks
        self.bytes_read += n
        if self.on_bytes is not None and n:
            self.on_bytes(n)

    def messages(self) -> Iterator[tuple[str, bytes]]:
        """Yield ``(topic, data)`` for every message of every file (in log-time order where a
        file has an index, :func:`file_records`), stopping at a torn end."""
        for file in self.files:
            with file.open("rb") as raw:
                topics: dict[int, str] = {}
                schemas: dict[int, str] = {}
                counting = cast(IO[bytes], _CountingStream(raw, self._count))
                try:
                    for record in file_records(counting):
                        if isinstance(record, Message):
                            topic = topics.get(record.channel_id)
                            if topic is not None:
                                yield topic, record.data
                        elif isinstance(record, Schema):
                            schemas[record.id] = record.name
                        elif isinstance(record, Channel):
                            topics[record.id] = record.topic
                            if record.topic in (ARENA_TOPIC, CHAIN_TOPIC, TRACERS_TOPIC):
                                problem = channel_problem(
                                    record.topic, schemas.get(record.schema_id, ""),
                                    record.message_encoding)
                                if problem:
                                    raise ContractError(f"{file.name}: {problem}")
                except FilamentLabError:
                    raise
                except Exception as err:  # noqa: BLE001 - any failure past this point is a torn file
                    self._damage = (file.name, err)
                    self.warning = self._damage_warning()
                    return

    def _damage_warning(self) -> str:
        assert self._damage is not None
        name, err = self._damage
        if isinstance(err, DamagedFile):
            return f"{name} is damaged ({err}); {self.n_frames} frames were read"
        return (f"{name} is truncated or damaged ({torn(err)}: a crash or a cut copy); the "
                f"{self.n_frames} frames before it were read")

    def __iter__(self) -> Iterator[Frame]:
        assembler = self._assembler = FrameAssembler()
        held: list[Frame] = []
        for topic, data in self.messages():
            if topic == ARENA_TOPIC:
                if self.arena is None:
                    self.arena = Arena.from_json(cdr.deserialize(data, STRING).data)
                    yield from self._release(held)
                    held = []
                continue
            if topic not in self._seen:
                continue
            stamp, frame_id, xy = cdr.pose_array_xy(data)
            self._seen[topic] += 1
            if frame_id != FRAME_ID:
                self.foreign_frame_ids.add(frame_id)
            push = assembler.push_chain if topic == CHAIN_TOPIC else assembler.push_tracers
            for frame in push(stamp, xy):
                if self.arena is None:
                    held.append(frame)
                else:
                    yield self._counted(frame)
        for frame in assembler.finish():
            if self.arena is None:
                held.append(frame)
            else:
                yield self._counted(frame)
        self._check_complete()
        yield from self._release(held)
        if self._damage is not None:  # the frames the tear completed are counted too
            self.warning = self._damage_warning()

    def _release(self, frames: list[Frame]) -> Iterator[Frame]:
        for frame in frames:
            yield self._counted(frame)

    def pairing_warnings(self) -> list[str]:
        """What went wrong in pairing /chain with /tracers, once the frames have been read:
        frames completed with the other topic's message of another stamp, and messages that
        made no frame of their own (one warning each, none for a clean bag)."""
        out = []
        stale = self._assembler.completed_with_stale if self._assembler is not None else 0
        if stale:
            out.append(f"{stale} of {self.n_frames} frames paired a /chain with a /tracers "
                       "message of another stamp (a dropped message, a bag not written in "
                       "time order, or the two topics stamped apart): those frames mix two "
                       "instants")
        chain, tracers = self._seen[CHAIN_TOPIC], self._seen[TRACERS_TOPIC]
        if self.n_frames < max(chain, tracers):
            out.append(f"{chain} /chain and {tracers} /tracers messages made only "
                       f"{self.n_frames} frames: messages that share a stamp were left out")
        return out

    def _counted(self, frame: Frame) -> Frame:
        self.n_frames += 1
        return frame

    def _check_complete(self) -> None:
        name = self.path.name
        if self.warning is not None and (self.arena is None or not all(self._seen.values())):
            # Cut before what is missing: say so, not that the bag never had it.
            missing = "/arena" if self.arena is None else "a whole frame"
            raise BagError(f"{name}: the bag is truncated or damaged before {missing} (it "
                           f"ends after {self.total_bytes} bytes)")
        if self.arena is None:
            raise ContractError(f"{name}: the bag has no /arena message")
        for topic, count in self._seen.items():
            if count == 0:
                raise ContractError(f"{name}: the bag has no {topic} messages")
