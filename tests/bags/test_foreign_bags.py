"""Bags and nodes that other tools made: no offered QoS, the mcap library's own ROS 2 writer, an
/arena that is not latched, a publisher whose QoS cannot match.

The foreign bags carry the messages of a reference bag, read by rosbags' AnyReader and written
by a writer that shares no code with filament-lab: mcap-ros2-support (a bare .mcap with
``ros2msg`` schemas, CDR encoded by the mcap library, no rosbag2 metadata at all) and rosbags'
Writer with no ``offered_qos_profiles``. Their reprocess must equal the original's, and so must
their live analysis through replay → analysis_node.
"""

from __future__ import annotations

import time
from pathlib import Path

import pytest
from ros_graph import Graph, publish_frames
from support import (
    LIVE_SCALARS,
    REFERENCE,
    assert_live_scalars_equal,
    assert_one_line_error,
    read_with_rosbags,
    reprocessed,
)

pytest.importorskip("rclpy")

#: The ros2msg definitions mcap-ros2-support encodes with (as rosbag2 stores them).
_HEADER = """================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec"""
MSGDEFS = {
    "geometry_msgs/msg/PoseArray": f"""std_msgs/Header header
geometry_msgs/Pose[] poses
{_HEADER}
================================================================================
MSG: geometry_msgs/Pose
geometry_msgs/Point position
geometry_msgs/Quaternion orientation
================================================================================
MSG: geometry_msgs/Point
float64 x
float64 y
float64 z
================================================================================
MSG: geometry_msgs/Quaternion
float64 x
float64 y
float64 z
float64 w""",
    "std_msgs/msg/String": "string data",
    "rosgraph_msgs/msg/Clock": """builtin_interfaces/Time clock
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec""",
}


def _as_dict(msg: object) -> object:
    """A rosbags message as the plain dicts and lists mcap-ros2-support encodes."""
    if hasattr(msg, "__dataclass_fields__"):
        return {k: _as_dict(getattr(msg, k)) for k in msg.__dataclass_fields__
                if k != "__msgtype__"}
    if isinstance(msg, list):
        return [_as_dict(m) for m in msg]
    return msg


def _messages(src: Path):
    from rosbags.highlevel import AnyReader

    with AnyReader([src]) as reader:
        for connection, stamp, raw in reader.messages():
            yield connection, stamp, raw, reader.deserialize(raw, connection.msgtype)


def write_with_mcap_ros2(src: Path, dst: Path, order=list, chunk_size: int = 1024**2) -> Path:
    """``src`` rewritten by mcap-ros2-support's Writer into the bare file ``dst``, its
    messages in the order ``order`` gives the list of them (as read, by default)."""
    from mcap_ros2.writer import Writer

    with dst.open("wb") as f:
        writer = Writer(f, chunk_size=chunk_size)
        schemas = {}
        for connection, stamp, _, msg in order(list(_messages(src))):
            if connection.msgtype not in schemas:
                schemas[connection.msgtype] = writer.register_msgdef(
                    connection.msgtype.replace("/msg/", "/"), MSGDEFS[connection.msgtype])
            writer.write_message(connection.topic, schemas[connection.msgtype], _as_dict(msg),
                                 log_time=stamp, publish_time=stamp)
        writer.finish()
    return dst


def write_with_rosbags_without_qos(src: Path, dst: Path) -> Path:
    """``src`` rewritten by rosbags' Writer (Jazzy typestore, v9) with no offered QoS."""
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS2_JAZZY)
    with Writer(dst, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        connections = {}
        for connection, stamp, raw, _ in _messages(src):
            if connection.topic not in connections:
                connections[connection.topic] = writer.add_connection(
                    connection.topic, connection.msgtype, typestore=store)
            writer.write(connections[connection.topic], stamp, raw)
    return dst


WRITERS = {"mcap_ros2": write_with_mcap_ros2, "rosbags_no_qos": write_with_rosbags_without_qos}


def topic_by_topic(messages: list) -> list:
    """/arena, then every /chain, then every /tracers (each keeps its log time and stamp)."""
    return sorted(messages, key=lambda m: (m[0].topic != "/arena", m[0].topic))


def _foreign(kind: str, reference: Path, tmp_path: Path) -> Path:
    """The growth bag rewritten by another writer: by mcap-ros2-support topic by topic in
    4 kB chunks (read in log-time order through the index, as ``ros2 bag play`` reads it),
    by rosbags in time order without offered QoS."""
    if kind == "mcap_ros2":
        return write_with_mcap_ros2(reference / "growth.mcap", tmp_path / "foreign.mcap",
                                    topic_by_topic, chunk_size=4096)
    return WRITERS[kind](reference / "growth.mcap", tmp_path / "foreign")


@pytest.mark.parametrize("kind", WRITERS)
def test_reprocess_of_a_foreign_bag_equals_the_original(tmp_path, reference, kind):
    rows, summary = reprocessed(_foreign(kind, reference, tmp_path), tmp_path / "foreign-out")
    want_rows, want = reprocessed(reference / "growth.mcap", tmp_path / "original-out")
    assert rows == want_rows
    assert {k: v for k, v in summary.items() if k != "bag"} == \
        {k: v for k, v in want.items() if k != "bag"}


@pytest.mark.parametrize("kind", WRITERS)
def test_replay_of_a_foreign_bag_through_analysis_equals_reprocess(tmp_path, reference, kind):
    """No offered QoS in the bag: replay gives /arena the contract's (latched), so the
    analysis gets it and every frame is analysed; a bag written topic by topic plays in
    time order. Both give what the bag as recorded gives offline."""
    from geometry_msgs.msg import PoseArray
    from rclpy.qos import QoSProfile, ReliabilityPolicy

    bag = _foreign(kind, reference, tmp_path)
    recorded = tmp_path / "analysis_bag"
    wanted = [f"/analysis/{n}" for n in LIVE_SCALARS]
    arrivals: list[tuple[str, int]] = []  # (topic, stamp in ns) as the listener gets them
    with Graph(tmp_path) as graph:
        for topic in ("/chain", "/tracers"):
            graph.listener().create_subscription(
                PoseArray, topic,
                lambda m, t=topic: arrivals.append(
                    (t, m.header.stamp.sec * 10**9 + m.header.stamp.nanosec)),
                QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE))
        graph.start("recorder", "recorder", output=recorded, discovery_period_s=0.2,
                    topics=wanted)
        graph.start("analysis", "analysis_node", reliable=True, queue_depth=1000)
        assert graph.wait_for_subscribers(wanted), graph.log("recorder")
        graph.start("replay", "replay", bag=bag, rate=8.0,
                    wait_for_subscribers=2)  # the analysis and the listener
        assert graph.wait("replay", timeout=60) == 0, graph.log("replay")
        time.sleep(1.5)
        assert graph.stop("analysis") == 0, graph.log("analysis")
        assert graph.stop("recorder") == 0, graph.log("recorder")
    assert "no /arena" not in graph.log("analysis"), graph.log("analysis")
    # The two topics go out together: at no arrival is one topic's newest stamp more than
    # 5 s of bag time (50 of its 240 frames) ahead of the other's. Played in file order,
    # every /chain came first, 23.9 s ahead.
    newest = {"/chain": -1, "/tracers": -1}
    lead = 0
    for topic, stamp in arrivals:
        newest[topic] = max(newest[topic], stamp)
        if min(newest.values()) >= 0:
            lead = max(lead, abs(newest["/chain"] - newest["/tracers"]))
    assert len(arrivals) == 480 and lead < 5e9, (len(arrivals), lead / 1e9)
    _, _, messages = read_with_rosbags(recorded)
    rows, _ = reprocessed(reference / "growth.mcap", tmp_path / "offline")
    assert_live_scalars_equal(messages, rows)


def test_analysis_takes_an_arena_that_is_not_latched(tmp_path):
    """A lab's own node that publishes /arena volatile (not latched) is still heard."""
    from rclpy.qos import QoSProfile, ReliabilityPolicy

    with Graph(tmp_path) as graph:
        graph.start("analysis", "analysis_node", reliable=True)
        volatile = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE)
        got = publish_frames(graph, arena_qos=volatile, frames_qos=volatile)
        assert graph.stop("analysis") == 0
    assert got == [1.5] * 5, graph.log("analysis")
    assert "incompatible" not in graph.log("analysis").lower()


def test_a_qos_mismatch_is_one_line_naming_topic_and_policies(tmp_path):
    """analysis_node asks for reliable frames; a camera node offers best effort."""
    from geometry_msgs.msg import PoseArray
    from rclpy.qos import QoSProfile, ReliabilityPolicy

    with Graph(tmp_path) as graph:
        graph.start("analysis", "analysis_node", reliable=True)
        node = graph.listener()
        best_effort = QoSProfile(depth=5, reliability=ReliabilityPolicy.BEST_EFFORT)
        node.create_publisher(PoseArray, "/tracers", best_effort)
        node.create_publisher(PoseArray, "/chain", best_effort)
        assert graph.spin_until(lambda: graph.log("analysis").count(" offers ") >= 2, 30)
        graph.spin(1.0)
        assert graph.stop("analysis") == 0
    log = graph.log("analysis")
    lines = sorted(line.split("]: ", 1)[-1] for line in log.splitlines() if " offers " in line)
    assert lines == [
        f"{topic}: a publisher offers reliability BEST_EFFORT where this subscription requests "
        "RELIABLE; its messages cannot arrive (reliable:=false takes both)"
        for topic in ("/chain", "/tracers")], log
    assert "New publisher discovered" not in log


@pytest.mark.parametrize("kind", WRITERS)
def test_replay_offers_the_contract_qos_when_the_bag_records_none(tmp_path, reference, kind):
    """/arena latched (a node started later still gets it), frames reliable: as the graph
    reports the replay's publishers."""
    from rclpy.qos import DurabilityPolicy, ReliabilityPolicy

    bag = _foreign(kind, reference, tmp_path)
    with Graph(tmp_path) as graph:
        node = graph.listener()
        graph.start("replay", "replay", bag=bag, rate=0.2)
        assert graph.spin_until(lambda: all(node.get_publishers_info_by_topic(t)
                                            for t in ("/arena", "/chain", "/tracers")), 30)
        arena = node.get_publishers_info_by_topic("/arena")[0].qos_profile
        chain = node.get_publishers_info_by_topic("/chain")[0].qos_profile
        assert graph.stop("replay") == 0, graph.log("replay")
    assert arena.durability == DurabilityPolicy.TRANSIENT_LOCAL
    assert arena.reliability == chain.reliability == ReliabilityPolicy.RELIABLE


def test_a_bag_not_written_in_time_order_is_read_in_time_order_or_warned_about(cli, tmp_path):
    """mcap-ros2-support's Writer, fed the growth bag's messages topic by topic (every /chain,
    then every /tracers: log times and stamps as recorded). Closed, the file has an index, and
    it is read in log-time order: the same summary as the bag as recorded (in file order it
    gave t* 48 s for 8 s, silently). Torn, it has none and is read in file order, and reprocess
    says how the frames went wrong; so it does for every message written twice."""
    import json
    import re

    def twice(messages):
        return [m for m in messages for _ in range(2 if m[0].topic != "/arena" else 1)]

    found = {}
    for name, order in (("as_recorded", list), ("topic_by_topic", topic_by_topic),
                        ("torn", topic_by_topic), ("twice", twice)):
        bag = write_with_mcap_ros2(REFERENCE / "growth.mcap", tmp_path / f"{name}.mcap", order,
                                   chunk_size=4096)
        if name == "torn":  # the footer, the index and the last chunk gone
            data = bag.read_bytes()
            bag.write_bytes(data[:int(0.9 * len(data))])
        proc = cli("reprocess", bag, "--out", tmp_path / name, "--no-report", "--quiet")
        assert proc.returncode == 0, proc.stderr
        found[name] = json.loads((tmp_path / name / "summary.json").read_text())
    recorded, reordered = found["as_recorded"], found["topic_by_topic"]
    assert recorded["warnings"] == reordered["warnings"]
    assert all(w.startswith("the centre of mass crossed the arena") for w in recorded["warnings"])
    assert {**reordered, "bag": recorded["bag"]} == recorded
    stale = [w for w in found["torn"]["warnings"]
             if re.match(r"\d+ of \d+ frames paired a /chain with a /tracers message of "
                         "another stamp", w)]
    assert len(stale) == 1 and any("truncated" in w for w in found["torn"]["warnings"]), found
    assert any(w.startswith("240 frames are stamped at or before the frame before them")
               for w in found["twice"]["warnings"]), found["twice"]


def test_a_contract_topic_of_another_type_or_encoding_is_named(cli, tmp_path):
    """A /chain written as std_msgs/String by mcap-ros2-support, and one written as JSON by
    mcap's own Writer (as Foxglove tools do): reprocess names the topic and what it holds (it
    said 'malformed PoseArray payload: unpack_from requires a buffer…'); replay leaves it out
    with a warning and plays the rest."""
    import json
    import os
    import subprocess

    from mcap.writer import Writer as McapWriter
    from mcap_ros2.writer import Writer
    from ros_graph import _domain, executable

    arena = json.dumps({"system": "robot", "arena_diameter_m": 1.0, "tracer_diameter_m": 0.02,
                        "n_tracers": 1, "bead_diameter_m": 0.03, "n_beads": 2,
                        "contour_length_m": 0.03})
    string = "string data\n"
    with (tmp_path / "typed.mcap").open("wb") as f:
        writer = Writer(f)
        schema = writer.register_msgdef("std_msgs/String", string)
        for topic in ("/arena", "/chain", "/tracers"):
            writer.write_message(topic, schema, {"data": arena}, log_time=0, publish_time=0)
        writer.finish()
    with (tmp_path / "json.mcap").open("wb") as f:
        writer = McapWriter(f)
        writer.start(profile="", library="test")
        schema_id = writer.register_schema(name="geometry_msgs/msg/PoseArray",
                                           encoding="jsonschema", data=b"{}")
        channel = writer.register_channel(topic="/chain", message_encoding="json",
                                          schema_id=schema_id)
        writer.add_message(channel_id=channel, log_time=0, publish_time=0,
                           data=json.dumps({"poses": []}).encode())
        writer.finish()
    for name, words in (("typed", "/chain holds std_msgs/String, not "
                                  "geometry_msgs/msg/PoseArray"),
                        ("json", "/chain is encoded as json, not CDR")):
        proc = cli("reprocess", tmp_path / f"{name}.mcap", "--out", tmp_path / name)
        assert_one_line_error(proc, words)
    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST", ROS_HOME=str(tmp_path),
               ROS_DOMAIN_ID=str(_domain()))
    proc = subprocess.run([executable("replay"), "--ros-args", "-p",
                           f"bag:={tmp_path / 'typed.mcap'}"], capture_output=True, text=True,
                          env=env, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert "not replaying /chain: /chain holds std_msgs/String" in proc.stderr, proc.stderr
    assert "published 1 messages" in proc.stderr + proc.stdout  # /arena alone
