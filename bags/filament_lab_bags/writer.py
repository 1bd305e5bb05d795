"""Writing contract topics to a rosbag2 MCAP directory through rosbags (Jazzy typestore, v9).

Every source (the sweeping model now, the simulator and the tracker later) records through
:class:`BagWriter`, so every bag carries /arena and plays back with ``ros2 bag play``.
"""

from __future__ import annotations

import shutil
import time
from pathlib import Path
from types import TracebackType
from typing import Any

import numpy as np
from rosbags.interfaces import (
    Qos,
    QosDurability,
    QosHistory,
    QosLiveliness,
    QosReliability,
    QosTime,
)
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.rosbag2.enums import CompressionFormat, CompressionMode

from . import cdr
from .contract import ARENA_TOPIC, CHAIN_TOPIC, CLOCK_TOPIC, TOPIC_TYPES, TRACERS_TOPIC, Arena
from .errors import OutputExistsError, check_writable

#: rosbag2's "infinite" and zero durations in offered QoS profiles.
QOS_NEVER = QosTime(sec=0x7FFFFFFF, nsec=0xFFFFFFFF)
QOS_ZERO = QosTime(sec=0, nsec=0)


def qos(*, latched: bool) -> Qos:
    """The offered QoS stored with a connection: transient-local for /arena, else volatile."""
    return Qos(
        history=QosHistory.KEEP_LAST,
        depth=1 if latched else 10,
        reliability=QosReliability.RELIABLE,
        durability=QosDurability.TRANSIENT_LOCAL if latched else QosDurability.VOLATILE,
        deadline=QOS_NEVER,
        lifespan=QOS_NEVER,
        liveliness=QosLiveliness.AUTOMATIC,
        liveliness_lease_duration=QOS_NEVER,
        avoid_ros_namespace_conventions=False,
    )


def offered_qos(profile: Any) -> Qos:
    """The Qos stored with a connection for a live publisher's rclpy ``QoSProfile`` (the
    recorder's), infinite and zero durations written as rosbag2 writes them."""

    def duration(value: Any) -> QosTime:
        ns = value.nanoseconds
        if ns == 0:
            return QOS_ZERO
        if ns < 0 or ns >= 0x7FFFFFFF * 1_000_000_000:
            return QOS_NEVER
        return QosTime(sec=ns // 1_000_000_000, nsec=ns % 1_000_000_000)

    return Qos(
        history=QosHistory(int(profile.history)),
        depth=int(profile.depth),
        reliability=QosReliability(int(profile.reliability)),
        durability=QosDurability(int(profile.durability)),
        deadline=duration(profile.deadline),
        lifespan=duration(profile.lifespan),
        liveliness=QosLiveliness(int(profile.liveliness)),
        liveliness_lease_duration=duration(profile.liveliness_lease_duration),
        avoid_ros_namespace_conventions=bool(profile.avoid_ros_namespace_conventions),
    )


def refuse_existing(path: Path, *, force: bool, keep: tuple[Path, ...] = (),
                    kind: str = "any", marker: str = "") -> None:
    """Raise before any work when ``path`` exists and ``force`` is false (nothing is touched),
    or when ``--force`` would delete more than an output: the current folder or one above it,
    the file system's root or the home folder, anything in ``keep`` (a command's inputs), or
    something other than the output's ``kind``.

    Args:
        path: The output.
        force: Whether ``--force`` was given.
        keep: The command's inputs.
        kind: ``"file"`` (an existing folder is not replaced, nor, with ``marker``, a file
            whose first 4 kB lack it), ``"bag"`` (only a folder of
            ``.mcap`` files and ``metadata.yaml``, or an empty one, is replaced) or
            ``"folder"`` (only one holding ``marker``, the file the command writes there, or
            an empty one); ``"any"`` checks none of these.
        marker: For ``kind="folder"``: the file that marks an earlier output of the command.

    Raises:
        OutputExistsError: ``path`` exists and ``force`` is false, or may not be replaced.
    """
    check_writable(path)
    if not (path.exists() or path.is_symlink()):
        return
    target = path.resolve()  # what --force could never replace is said first, with or without it
    here = Path.cwd().resolve()
    if target == here or target in here.parents or target == Path.home().resolve() \
            or target == Path(target.anchor):
        raise OutputExistsError(f"{path} is the current folder, one above it, the root or "
                                "the home folder: not replaced even with --force")
    for kept in keep:
        kept = Path(kept).resolve()
        if kept == target or target in kept.parents:
            raise OutputExistsError(f"{path} holds the input {kept}: not replaced even with "
                                    "--force; choose another output")
    _refuse_other_kind(path, target, kind=kind, marker=marker)
    if not force:
        raise OutputExistsError(f"{path} exists; pass --force to overwrite it")


def _refuse_other_kind(path: Path, target: Path, *, kind: str, marker: str) -> None:
    """--force replaces an earlier output of the same kind, never a folder of other things."""
    if kind == "file" and target.is_dir():
        raise OutputExistsError(f"{path} is a folder and the output is a file: not replaced "
                                "even with --force; name the file to write")
    if kind == "file" and marker and target.is_file():
        with target.open("rb") as stream:
            head = stream.read(4096)
        if marker.encode() not in head:
            raise OutputExistsError(f"{path} is not an earlier output of this command (no "
                                    f"{marker} in it): not replaced even with --force")
    if kind not in ("bag", "folder"):
        return
    what = "bag" if kind == "bag" else "output folder"
    if not target.is_dir():
        raise OutputExistsError(f"{path} is a file, not a {what}: not replaced even with "
                                "--force")
    names = sorted(entry.name for entry in target.iterdir())
    if kind == "bag":
        other = [n for n in names if not (n.endswith(".mcap") or n == "metadata.yaml")]
    else:
        other = [] if marker in names else names
    if other:
        shown = ", ".join(other[:3]) + (", …" if len(other) > 3 else "")
        raise OutputExistsError(f"{path} holds {shown}, not "
                                + ("a bag's files" if kind == "bag" else f"an earlier output "
                                   f"(no {marker})")
                                + ": not replaced even with --force")


def prepare_output(path: Path, *, force: bool, keep: tuple[Path, ...] = (),
                   kind: str = "any", marker: str = "") -> None:
    """Refuse an existing output unless ``force``; with ``force`` remove it (never the current
    folder or above, an input in ``keep``, nor something other than ``kind``:
    :func:`refuse_existing`). Creates parents.

    Raises:
        OutputExistsError: ``path`` exists and ``force`` is false, or may not be replaced.
    """
    refuse_existing(path, force=force, keep=keep, kind=kind, marker=marker)
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.exists() or path.is_symlink():
        if path.is_dir() and not path.is_symlink():
            shutil.rmtree(path)
        else:
            path.unlink()


class TopicWriter:
    """A rosbag2 MCAP directory open for writing any topics, durable to within ``flush_every_s``.

    rosbags' MCAP storage holds messages in a 1 MiB chunk in memory and writes the index only
    on close, so a crash would lose the open chunk (tens of frames). This wrapper closes the
    chunk and flushes the file to the operating system at least every ``flush_every_s`` of wall
    time; after ``kill -9`` the file ends at a chunk boundary no more than that old, and
    :class:`filament_lab_bags.reader.BagFrames` reads it (no footer, no metadata.yaml) to the end.

    Args:
        path: Bag directory to create.
        force: Replace an existing ``path``; otherwise an existing path is refused.
        compress: zstd-compress chunks.
        flush_every_s: Longest wall time a written message may sit in memory (s).
    """

    def __init__(self, path: Path | str, *, force: bool = False, compress: bool = True,
                 flush_every_s: float = 1.0) -> None:
        self.path = Path(path)
        prepare_output(self.path, force=force, kind="bag")
        self.flush_every_s = float(flush_every_s)
        self._writer = Writer(self.path, version=9, storage_plugin=StoragePlugin.MCAP)
        if compress:
            self._writer.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)
        self._connections: dict[str, Any] = {}
        self._flushed_at = time.monotonic()
        self.n_messages = 0

    def open(self) -> TopicWriter:
        """Create the directory and the MCAP file; returns ``self``."""
        self._writer.open()
        return self

    def __enter__(self) -> TopicWriter:
        return self.open()

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()

    def add_topic(self, topic: str, msgtype: str, *, offered_qos: list[Qos] | None = None) -> None:
        """Declare a topic of type ``msgtype`` (e.g. ``geometry_msgs/msg/PoseArray``).

        Raises:
            KeyError: rosbags' Jazzy typestore does not know ``msgtype``.
        """
        store = cdr.typestore()
        if msgtype not in store.types:
            raise KeyError(msgtype)
        self._connections[topic] = self._writer.add_connection(
            topic, msgtype, typestore=store,
            offered_qos_profiles=offered_qos or [qos(latched=False)])

    def write(self, topic: str, stamp_ns: int, data: bytes | memoryview) -> None:
        """Write serialised bytes on a declared topic, log time ``stamp_ns`` (ns)."""
        self._writer.write(self._connections[topic], int(stamp_ns), data)
        self.n_messages += 1
        if time.monotonic() - self._flushed_at >= self.flush_every_s:
            self.flush()

    def flush(self) -> None:
        """Close the open chunk and hand the file to the operating system."""
        storage: Any = self._writer.storage  # rosbags' MCAP storage: its chunk is internal
        if storage is not None:
            if storage.chunk.bio.tell():
                storage.close_chunk()
            storage.bio.flush()
        self._flushed_at = time.monotonic()

    def close(self) -> None:
        """Write the index, the footer and metadata.yaml (idempotent)."""
        if self._writer.storage is not None:
            self._writer.close()


class BagWriter:
    """Context manager writing /arena, /chain, /tracers and /clock to a rosbag2 MCAP directory.

    Args:
        path: Bag directory to create (must not exist unless ``force``).
        arena: The experiment description, written first as the latched /arena message.
        force: Replace an existing ``path``.
        compress: zstd-compress chunks (smaller files, slower writing).
        flush_every_s: Longest wall time a frame may sit in memory (s); see :class:`TopicWriter`.
    """

    def __init__(self, path: Path | str, *, arena: Arena, force: bool = False,
                 compress: bool = True,
                 flush_every_s: float = 1.0) -> None:
        self.path = Path(path)
        self.arena = arena
        self._topics = TopicWriter(self.path, force=force, compress=compress,
                                   flush_every_s=flush_every_s)
        self._arena_written = False
        self.n_frames = 0

    def __enter__(self) -> BagWriter:
        self._topics.open()
        for topic, msgtype in TOPIC_TYPES.items():
            self._topics.add_topic(topic, msgtype,
                                   offered_qos=[qos(latched=topic == ARENA_TOPIC)])
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self._topics.close()

    def write_frame(
        self,
        stamp_ns: int,
        *,
        tracers_m: np.ndarray,
        beads_m: np.ndarray,
        bead_yaw_rad: np.ndarray | None = None,
        clock: bool = True,
    ) -> None:
        """Write one instant: /clock (optional), /chain and /tracers, all stamped ``stamp_ns``.

        Args:
            stamp_ns: Header stamp and log time (ns).
            tracers_m: Tracer centres, shape (N_t, 2), m.
            beads_m: Bead centres head first, shape (N, 2), m.
            bead_yaw_rad: Local tangent of each bead, shape (N,), rad; from the chain if omitted.
            clock: Also write /clock.
        """
        if not self._arena_written:
            self._write(ARENA_TOPIC, stamp_ns, cdr.serialize_string(self.arena.to_json()))
            self._arena_written = True
        for topic, data in frame_messages(stamp_ns, tracers_m=tracers_m, beads_m=beads_m,
                                          bead_yaw_rad=bead_yaw_rad, clock=clock):
            self._write(topic, stamp_ns, data)
        self.n_frames += 1

    def write_raw(self, topic: str, stamp_ns: int, data: bytes) -> None:
        """Write already serialised bytes on a contract topic."""
        self._write(topic, stamp_ns, data)

    def _write(self, topic: str, stamp_ns: int, data: bytes) -> None:
        self._topics.write(topic, stamp_ns, data)


def frame_messages(stamp_ns: int, *, tracers_m: np.ndarray, beads_m: np.ndarray,
                   bead_yaw_rad: np.ndarray | None = None,
                   clock: bool = True) -> list[tuple[str, bytes]]:
    """The CDR messages of one instant, in publication order: /clock (optional), /chain,
    /tracers, all stamped ``stamp_ns``. Bags (:meth:`BagWriter.write_frame`) and live
    publishers (sim_node) encode frames through this one function.

    Args:
        stamp_ns: Header stamp (ns).
        tracers_m: Tracer centres, shape (N_t, 2), m.
        beads_m: Bead centres head first, shape (N, 2), m.
        bead_yaw_rad: Local tangent of each bead, shape (N,), rad; from the chain if omitted.
        clock: Include /clock.
    """
    if bead_yaw_rad is None:
        bead_yaw_rad = chain_yaw(beads_m)
    messages = [(CLOCK_TOPIC, cdr.serialize_clock(stamp_ns))] if clock else []
    messages.append((CHAIN_TOPIC, cdr.serialize_pose_array(stamp_ns, beads_m, bead_yaw_rad)))
    messages.append((TRACERS_TOPIC, cdr.serialize_pose_array(stamp_ns, tracers_m)))
    return messages


def chain_yaw(beads_m: np.ndarray) -> np.ndarray:
    """Local tangent angle of each bead of a head-first chain, pointing towards the head (rad).

    Interior beads take the direction of the chord between their neighbours; a single bead 0.
    """
    beads = np.asarray(beads_m, dtype=np.float64).reshape(-1, 2)
    if len(beads) < 2:
        return np.zeros(len(beads))
    forward = np.empty_like(beads)
    forward[1:-1] = beads[:-2] - beads[2:]
    forward[0] = beads[0] - beads[1]
    forward[-1] = beads[-2] - beads[-1]
    return np.arctan2(forward[:, 1], forward[:, 0])
