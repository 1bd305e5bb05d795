"""The numpy PoseArray path must equal rosbags' deserialiser on every message used."""

import numpy as np
import pytest
from bags import cdr
from bags.contract import CHAIN_TOPIC, POSE_ARRAY, TRACERS_TOPIC
from bags.reader import BagFrames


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
