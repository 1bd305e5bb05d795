"""CDR encoding of the contract messages: rosbags' Jazzy typestore, plus one fast read path.

Serialisation goes through rosbags (its bytes are identical to rclpy's), except for PoseArray,
the one high-rate message. Through rosbags a PoseArray costs one Python object per pose (about
1.4 ms to read and 2 ms to write 600 poses), which caps reprocessing near 300 frames/s and eats
the live latency budget; :func:`pose_array_xy` and :func:`serialize_pose_array` instead view and
build the little-endian payload as a numpy array (a few µs). tests/bags/test_cdr.py checks both
against rosbags on every message of the reference bags, and reading anything not little-endian
falls back to rosbags.
"""

from __future__ import annotations

import struct
from functools import cache
from typing import Any

import numpy as np
from rosbags.typesys import Stores, get_typestore
from rosbags.typesys.store import Typestore

from .contract import CLOCK, FRAME_ID, POSE_ARRAY, STRING
from .errors import ContractError

_CDR_LE = b"\x00\x01"
_U32 = struct.Struct("<I")
_STAMP = struct.Struct("<iI")


@cache
def typestore() -> Typestore:
    """The ROS 2 Jazzy typestore (rosbags silently uses Foxy definitions without one)."""
    return get_typestore(Stores.ROS2_JAZZY)


def _types() -> Any:
    return typestore().types


def _header(stamp_ns: int, frame_id: str) -> Any:
    types = _types()
    sec, nanosec = divmod(int(stamp_ns), 1_000_000_000)
    return types["std_msgs/msg/Header"](
        stamp=types["builtin_interfaces/msg/Time"](sec=sec, nanosec=nanosec), frame_id=frame_id
    )


def serialize_pose_array(
    stamp_ns: int, xy_m: np.ndarray, yaw_rad: np.ndarray | None = None, *, frame_id: str = FRAME_ID
) -> bytes:
    """CDR bytes of a PoseArray with planar positions and yaw, built with numpy (no per-pose
    objects).

    The inverse of :func:`pose_array_xy`; tests/bags/test_cdr.py checks the bytes equal
    rosbags' (:func:`serialize_pose_array_rosbags`) for every message of the reference bags.
    rosbags builds one object per pose (1.2 ms for 600 poses); this takes about 20 µs
    (bench/bench_cdr.py), which is what lets the simulator and the tracker publish at hundreds
    of frames per second.

    Args:
        stamp_ns: Header stamp (ns).
        xy_m: Positions, shape (n, 2), m.
        yaw_rad: Heading of each pose, shape (n,), rad; 0 when omitted.
        frame_id: Header frame.
    """
    xy = np.asarray(xy_m, dtype=np.float64).reshape(-1, 2)
    sec, nanosec = divmod(int(stamp_ns), 1_000_000_000)
    name = frame_id.encode() + b"\x00"
    head = bytearray(_CDR_LE + b"\x00\x00")
    head += _STAMP.pack(sec, nanosec) + _U32.pack(len(name)) + name
    head += bytes(-(len(head) - 4) % 4)
    head += _U32.pack(len(xy))
    if len(xy):
        head += bytes(-(len(head) - 4) % 8)
    poses = np.zeros((len(xy), 7), dtype="<f8")
    poses[:, :2] = xy
    if yaw_rad is None:
        poses[:, 6] = 1.0
    else:
        yaw = np.asarray(yaw_rad, dtype=np.float64)
        poses[:, 5] = np.sin(yaw / 2)
        poses[:, 6] = np.cos(yaw / 2)
    return bytes(head) + poses.tobytes()


def serialize_pose_array_rosbags(
    stamp_ns: int, xy_m: np.ndarray, yaw_rad: np.ndarray | None = None, *, frame_id: str = FRAME_ID
) -> bytes:
    """The same bytes as :func:`serialize_pose_array`, through rosbags' serialiser (reference)."""
    types = _types()
    pose, point, quat = (
        types["geometry_msgs/msg/Pose"],
        types["geometry_msgs/msg/Point"],
        types["geometry_msgs/msg/Quaternion"],
    )
    xy = np.asarray(xy_m, dtype=np.float64).reshape(-1, 2)
    yaw = np.zeros(len(xy)) if yaw_rad is None else np.asarray(yaw_rad, dtype=np.float64)
    qz, qw = np.sin(yaw / 2).tolist(), np.cos(yaw / 2).tolist()
    poses = [
        pose(position=point(x=x, y=y, z=0.0), orientation=quat(x=0.0, y=0.0, z=z, w=w))
        for (x, y), z, w in zip(xy.tolist(), qz, qw)
    ]
    msg = types[POSE_ARRAY](header=_header(stamp_ns, frame_id), poses=poses)
    return bytes(typestore().serialize_cdr(msg, POSE_ARRAY))


def serialize_string(text: str) -> bytes:
    """CDR bytes of a std_msgs/String."""
    return bytes(typestore().serialize_cdr(_types()[STRING](data=text), STRING))


def serialize_clock(stamp_ns: int) -> bytes:
    """CDR bytes of a rosgraph_msgs/Clock."""
    sec, nanosec = divmod(int(stamp_ns), 1_000_000_000)
    clock = _types()[CLOCK](clock=_types()["builtin_interfaces/msg/Time"](sec=sec, nanosec=nanosec))
    return bytes(typestore().serialize_cdr(clock, CLOCK))


def deserialize(data: bytes, msgtype: str) -> Any:
    """Deserialise any contract message through rosbags.

    Raises:
        ContractError: The payload is not a valid ``msgtype`` (truncated or corrupted).
    """
    try:
        return typestore().deserialize_cdr(data, msgtype)
    except Exception as err:  # noqa: BLE001 - rosbags raises SerdeError, struct, index errors
        raise ContractError(f"malformed {msgtype} payload: {err}") from None


def pose_array_xy(data: bytes | memoryview) -> tuple[int, str, np.ndarray]:
    """Stamp, frame id and planar positions of a CDR PoseArray, without per-pose objects.

    Returns:
        ``(stamp_ns, frame_id, xy)`` with ``xy`` of shape (n, 2), m (a copy).

    Raises:
        ContractError: The payload is truncated or inconsistent.
    """
    buf = memoryview(data)
    if bytes(buf[:2]) != _CDR_LE:
        return _pose_array_xy_rosbags(bytes(buf))
    try:
        sec, nanosec = _STAMP.unpack_from(buf, 4)
        (strlen,) = _U32.unpack_from(buf, 12)
        frame_id = bytes(buf[16 : 16 + strlen]).rstrip(b"\x00").decode()
        offset = 16 + strlen
        offset += -(offset - 4) % 4
        (count,) = _U32.unpack_from(buf, offset)
        offset += 4
        if count:
            offset += -(offset - 4) % 8
        if len(buf) < offset + 56 * count:
            raise ContractError("PoseArray payload is shorter than its pose count")
        poses = np.frombuffer(buf, dtype="<f8", count=7 * count, offset=offset)
    except (struct.error, UnicodeDecodeError, ValueError) as err:
        raise ContractError(f"malformed PoseArray payload: {err}") from None
    return sec * 1_000_000_000 + nanosec, frame_id, poses.reshape(count, 7)[:, :2].copy()


def _pose_array_xy_rosbags(data: bytes) -> tuple[int, str, np.ndarray]:
    msg = deserialize(data, POSE_ARRAY)
    xy = np.array([(p.position.x, p.position.y) for p in msg.poses], dtype=np.float64)
    stamp = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec
    return stamp, msg.header.frame_id, xy.reshape(-1, 2)
