"""The numpy PoseArray paths must equal rosbags' serialiser and deserialiser byte for byte."""

import numpy as np
import pytest
from filament_lab_bags import cdr
from filament_lab_bags.contract import CHAIN_TOPIC, POSE_ARRAY, TRACERS_TOPIC
from filament_lab_bags.reader import BagFrames


def _via_rosbags(data):
    msg = cdr.deserialize(data, POSE_ARRAY)
    xy = np.array([(p.position.x, p.position.y) for p in msg.poses]).reshape(-1, 2)
    return msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec, msg.header.frame_id, xy


@pytest.mark.parametrize("n", [0, 1, 7, 600])
@pytest.mark.parametrize("frame_id", ["", "a", "arena", "arena_7", "abcdefgh"])
def test_fast_path_equals_rosbags(n, frame_id):
    rng = np.random.default_rng(n)
    xy = rng.normal(size=(n, 2))
    data = cdr.serialize_pose_array(1_234_567_890_123, xy, rng.uniform(-3, 3, n),
                                    frame_id=frame_id)
    stamp, fid, got = cdr.pose_array_xy(data)
    ref = _via_rosbags(data)
    assert (stamp, fid) == ref[:2] == (1_234_567_890_123, frame_id)
    assert np.array_equal(got, ref[2]) and np.array_equal(got, xy)


@pytest.mark.parametrize("n", [0, 1, 2, 7, 600])
@pytest.mark.parametrize("frame_id", ["", "a", "ab", "abc", "arena", "arena_7", "abcdefgh"])
@pytest.mark.parametrize("stamp", [0, 999_999_999, 1_234_567_890_123])
def test_numpy_writer_equals_rosbags_bytes(n, frame_id, stamp):
    rng = np.random.default_rng(n + len(frame_id))
    xy, yaw = rng.normal(size=(n, 2)), rng.uniform(-3, 3, n)
    for heading in (yaw, None):
        fast = cdr.serialize_pose_array(stamp, xy, heading, frame_id=frame_id)
        ref = cdr.serialize_pose_array_rosbags(stamp, xy, heading, frame_id=frame_id)
        assert fast == ref


def test_every_reference_message_rewrites_identically(reference):
    checked = 0
    for topic, data in BagFrames(reference / "glide").messages():
        if topic == CHAIN_TOPIC:
            msg = cdr.deserialize(data, POSE_ARRAY)
            xy = np.array([(p.position.x, p.position.y) for p in msg.poses])
            yaw = 2 * np.arctan2([p.orientation.z for p in msg.poses],
                                 [p.orientation.w for p in msg.poses])
            stamp = msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec
            again = cdr.pose_array_xy(cdr.serialize_pose_array(stamp, xy, yaw))
            assert again[0] == stamp and np.array_equal(again[2], xy)
            checked += 1
    assert checked == 160


def test_big_endian_falls_back_to_rosbags():
    store = cdr.typestore()
    msg = store.deserialize_cdr(cdr.serialize_pose_array(5, np.array([[1.0, 2.0]])), POSE_ARRAY)
    big = bytes(store.serialize_cdr(msg, POSE_ARRAY, little_endian=False))
    assert big[1] == 0
    stamp, _, xy = cdr.pose_array_xy(big)
    assert stamp == 5 and np.array_equal(xy, [[1.0, 2.0]])


def test_every_reference_message(reference):
    checked = 0
    for bag in ("glide", "growth.mcap", "alone"):
        for topic, data in BagFrames(reference / bag).messages():
            if topic in (CHAIN_TOPIC, TRACERS_TOPIC):
                stamp, fid, xy = cdr.pose_array_xy(data)
                ref = _via_rosbags(data)
                assert (stamp, fid) == ref[:2] and np.array_equal(xy, ref[2])
                checked += 1
    assert checked == 2 * (160 + 240 + 120)


def test_yaw_is_stored_as_quaternion():
    data = cdr.serialize_pose_array(0, np.zeros((1, 2)), np.array([np.pi / 2]))
    q = cdr.deserialize(data, POSE_ARRAY).poses[0].orientation
    assert np.isclose(q.z, np.sin(np.pi / 4)) and np.isclose(q.w, np.cos(np.pi / 4))


def test_big_endian_stamp_and_several_poses():
    store = cdr.typestore()
    xy = np.array([[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]])
    msg = store.deserialize_cdr(cdr.serialize_pose_array(3_000_000_007, xy), POSE_ARRAY)
    big = bytes(store.serialize_cdr(msg, POSE_ARRAY, little_endian=False))
    stamp, frame_id, got = cdr.pose_array_xy(big)
    assert (stamp, frame_id) == (3_000_000_007, "arena") and np.array_equal(got, xy)


def test_little_endian_never_takes_the_rosbags_path(monkeypatch):
    """The numpy path is the point (about 160× faster): rosbags is only the big-endian
    fallback."""
    def refuse(_data):
        raise AssertionError("rosbags path taken")

    monkeypatch.setattr(cdr, "_pose_array_xy_rosbags", refuse)
    data = cdr.serialize_pose_array(7, np.ones((4, 2)))
    assert cdr.pose_array_xy(data)[0] == 7


@pytest.mark.parametrize("frame_id", ["BOX", "aXX", "X"])
def test_frame_ids_keep_every_character(frame_id):
    data = cdr.serialize_pose_array(1, np.zeros((2, 2)), frame_id=frame_id)
    assert cdr.pose_array_xy(data)[1] == frame_id == _via_rosbags(data)[1]


def test_a_truncated_payload_is_a_contract_error():
    from filament_lab_bags.errors import ContractError

    data = cdr.serialize_pose_array(1, np.zeros((10, 2)))
    with pytest.raises(ContractError, match="^PoseArray payload is shorter than its pose count$"):
        cdr.pose_array_xy(data[:-8])
    with pytest.raises(ContractError, match="^malformed PoseArray payload: "):
        cdr.pose_array_xy(data[:10])


@pytest.mark.parametrize("stamp", [0, 999_999_999, 1_000_000_000, 1_234_567_890_123])
def test_clock_encoding_against_rosbags(stamp):
    msg = cdr.deserialize(cdr.serialize_clock(stamp), "rosgraph_msgs/msg/Clock")
    assert msg.clock.sec * 10**9 + msg.clock.nanosec == stamp
    assert 0 <= msg.clock.nanosec < 10**9


def test_a_corrupted_message_is_a_contract_error():
    from filament_lab_bags.errors import ContractError

    with pytest.raises(ContractError, match="^malformed std_msgs/msg/String payload: "):
        cdr.deserialize(b"\x00\x01\x00\x00\xff\xff\xff\x7fabc", "std_msgs/msg/String")
