"""analysis_node on bad input: each kind logged once, frames held for a late /arena, no crash."""

import json

import numpy as np
import pytest
from filament_lab_bags import cdr
from filament_lab_bags.contract import Arena
from ros_graph import Graph

pytest.importorskip("rclpy")
from rclpy.qos import QoSProfile, ReliabilityPolicy

RELIABLE = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)

ARENA = Arena(system="robot", arena_diameter_m=1.2, tracer_diameter_m=0.02, n_tracers=4,
              bead_diameter_m=0.045, n_beads=3, contour_length_m=0.09)
TRACERS = np.array([[0.0, 0.0], [0.02, 0.0], [0.3, 0.3], [-0.3, 0.1]])  # one pair, two singles
BEADS = np.array([[0.1, -0.2], [0.055, -0.2], [0.01, -0.2]])


def _source(graph):
    """The listener node with publishers of /chain, /tracers (reliable) and /arena (latched)."""
    from geometry_msgs.msg import PoseArray
    from rclpy.qos import DurabilityPolicy
    from std_msgs.msg import String

    node = graph.listener()
    arena = node.create_publisher(String, "/arena", QoSProfile(
        depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL,
        reliability=ReliabilityPolicy.RELIABLE))
    return (node, node.create_publisher(PoseArray, "/chain", RELIABLE),
            node.create_publisher(PoseArray, "/tracers", RELIABLE), arena)


def test_bad_input_is_logged_once_and_never_fatal(tmp_path):
    from std_msgs.msg import Float64, String

    sizes = []
    with Graph(tmp_path) as graph:
        node, chain, tracers, arena = _source(graph)
        node.create_subscription(Float64, "/analysis/mean_cluster_size",
                                 lambda m: sizes.append(m.data), RELIABLE)
        graph.start("analysis", "analysis_node", reliable=True)
        assert graph.spin_until(lambda: chain.get_subscription_count() > 0
                                and node.count_publishers("/analysis/mean_cluster_size"), 30)
        graph.spin(0.5)
        stamp = iter(range(10**9, 10**12, 10**8))

        def frame(xy=TRACERS, beads=BEADS, frame_id="arena"):
            t = next(stamp)
            chain.publish(cdr.serialize_pose_array(t, beads, frame_id=frame_id))
            tracers.publish(cdr.serialize_pose_array(t, xy, frame_id=frame_id))
            graph.spin(0.05)

        for _ in range(3):  # before /arena: held
            frame()
        graph.spin(5.5)  # the no-/arena check runs every 5 s
        assert sizes == []
        arena.publish(String(data="{not json"))
        graph.spin(0.3)
        arena.publish(String(data=ARENA.to_json()))
        assert graph.spin_until(lambda: len(sizes) == 3, 10), sizes
        assert sizes == pytest.approx([4 / 3] * 3)
        for _ in range(2):
            frame(frame_id="camera")
            frame(xy=np.vstack([TRACERS, [[np.nan, 0.0]]]))
            frame(xy=TRACERS[:3])
            frame(xy=TRACERS)
            chain.publish(b"\x00\x01\x00\x00garbage")
            graph.spin(0.1)
        assert graph.spin_until(lambda: len(sizes) == 11, 10), sizes
        # NaN dropped: the frame reads as the four finite tracers.
        assert sizes[3:7] == pytest.approx([4 / 3, 4 / 3, 3 / 2, 4 / 3])
        assert graph.procs["analysis"].poll() is None
        assert graph.stop("analysis") == 0
    log = graph.log("analysis")
    for words in ("no /arena has been received", "malformed /arena", "frame_id 'camera'",
                  "non-finite positions", "tracer count changed", "undecodable"):
        assert log.count(words) == 1, (words, log)
    assert "Traceback" not in log


def test_summary_and_markers(tmp_path):
    from std_msgs.msg import Float64MultiArray, String
    from visualization_msgs.msg import MarkerArray

    got = {"summary": [], "markers": [], "histogram": []}
    with Graph(tmp_path) as graph:
        node, chain, tracers, arena = _source(graph)
        node.create_subscription(String, "/analysis/summary",
                                 lambda m: got["summary"].append(json.loads(m.data)), 10)
        node.create_subscription(MarkerArray, "/analysis/markers",
                                 lambda m: got["markers"].append(m), 10)
        node.create_subscription(Float64MultiArray, "/analysis/cluster_size_histogram",
                                 lambda m: got["histogram"].append(list(m.data)), RELIABLE)
        arena.publish(String(data=ARENA.to_json()))
        graph.start("analysis", "analysis_node", reliable=True, refresh_period_s=0.2,
                    marker_period_s=0.1)
        assert graph.spin_until(lambda: chain.get_subscription_count() > 0, 30)
        graph.spin(0.5)
        for k in range(20):
            t = 10**9 + k * 10**8
            chain.publish(cdr.serialize_pose_array(t, BEADS + [0.01 * k, 0.0]))
            tracers.publish(cdr.serialize_pose_array(t, TRACERS))
            graph.spin(0.05)
        assert graph.spin_until(lambda: got["summary"] and got["summary"][-1]["n_frames"] == 20
                                and got["markers"], 10)
        graph.stop("analysis")
    summary = got["summary"][-1]
    assert summary["t_star"] == pytest.approx(1.2 / 0.1)  # D / v̄ with v̄ = 0.1 m/s
    assert summary["s_L"] is None  # a constant ⟨s⟩ has no growth to fit
    assert got["histogram"][-1] == pytest.approx([2 / 3, 1 / 3])  # P(1), P(2) of 3 clusters
    by_ns = {m.ns: m for m in got["markers"][-1].markers}
    assert set(by_ns) == {"arena", "filament", "head", "tracers"}
    assert len(by_ns["tracers"].points) == 4 and len(by_ns["filament"].points) == 3
    colours = [(c.r, c.g, c.b) for c in by_ns["tracers"].colors]
    assert colours[0] == colours[1] != colours[2] and colours[2] == colours[3]
    assert all(m.header.frame_id == "arena" for m in by_ns.values())


def test_use_sim_time_paces_the_refresh_by_clock(tmp_path):
    """With use_sim_time the periodic results follow /clock: five simulated seconds give about
    five summaries however long they take on the wall, and none come while /clock stands."""
    from rosgraph_msgs.msg import Clock
    from std_msgs.msg import String

    summaries = []
    with Graph(tmp_path) as graph:
        node, chain, tracers, arena = _source(graph)
        clock = node.create_publisher(Clock, "/clock", RELIABLE)
        node.create_subscription(String, "/analysis/summary",
                                 lambda m: summaries.append(json.loads(m.data)), 10)
        arena.publish(String(data=ARENA.to_json()))
        graph.start("analysis", "analysis_node", use_sim_time=True, reliable=True,
                    refresh_period_s=1.0)
        assert graph.spin_until(lambda: chain.get_subscription_count() > 0
                                and clock.get_subscription_count() > 0, 30)
        graph.spin(0.5)
        for k in range(51):  # 5 s of simulated time in about 1.5 s of wall time
            t = k * 10**8
            msg = Clock()
            msg.clock.sec, msg.clock.nanosec = divmod(t, 10**9)
            clock.publish(msg)
            chain.publish(cdr.serialize_pose_array(t, BEADS + [0.01 * k, 0.0]))
            tracers.publish(cdr.serialize_pose_array(t, TRACERS))
            graph.spin(0.03)
        graph.spin(0.5)
        during = len(summaries)
        graph.spin(3.0)  # the clock stands still: no refresh
        after = len(summaries)
        graph.stop("analysis")
    assert 3 <= during <= 6, during
    assert after == during


def test_time_going_backwards_starts_a_new_analysis(tmp_path):
    """A looped replay sends the bag's stamps again: the analysis starts over, not mixes."""
    from std_msgs.msg import String

    summaries = []
    with Graph(tmp_path) as graph:
        node, chain, tracers, arena = _source(graph)
        node.create_subscription(String, "/analysis/summary",
                                 lambda m: summaries.append(json.loads(m.data)), 10)
        arena.publish(String(data=ARENA.to_json()))
        graph.start("analysis", "analysis_node", reliable=True, refresh_period_s=0.2)
        assert graph.spin_until(lambda: chain.get_subscription_count() > 0, 30)
        graph.spin(0.5)
        for loop in range(2):
            for k in range(12 - 5 * loop):
                t = 10**9 + k * 10**8
                chain.publish(cdr.serialize_pose_array(t, BEADS + [0.01 * k, 0.0]))
                tracers.publish(cdr.serialize_pose_array(t, TRACERS))
                graph.spin(0.03)
            graph.spin(0.6)
        graph.stop("analysis")
    assert summaries[-1]["n_frames"] == 7  # the second pass alone
    assert graph.log("analysis").count("time went backwards") == 1


def test_a_new_arena_starts_a_new_analysis(tmp_path):
    """The same /arena again changes nothing; a different one (a new experiment: tracers of
    twice the diameter) starts the analysis over with its own link distance: two tracers
    0.035 m apart are two clusters at d = 0.02 m (link 0.024 m), one at d = 0.04 m."""
    from std_msgs.msg import Float64, String

    summaries, sizes = [], []
    with Graph(tmp_path) as graph:
        node, chain, tracers, arena = _source(graph)
        node.create_subscription(String, "/analysis/summary",
                                 lambda m: summaries.append(json.loads(m.data)), 10)
        node.create_subscription(Float64, "/analysis/n_clusters",
                                 lambda m: sizes.append(m.data), RELIABLE)
        arena.publish(String(data=ARENA.to_json()))
        graph.start("analysis", "analysis_node", reliable=True, refresh_period_s=0.2)
        assert graph.spin_until(lambda: chain.get_subscription_count() > 0, 30)
        graph.spin(0.5)
        spread = np.array([[0.0, 0.0], [0.035, 0.0], [0.3, 0.3], [-0.3, 0.1]])

        def send(first, n):
            for k in range(first, first + n):
                t = 10**9 + k * 10**8
                chain.publish(cdr.serialize_pose_array(t, BEADS + [0.01 * k, 0.0]))
                tracers.publish(cdr.serialize_pose_array(t, spread))
                graph.spin(0.03)
            graph.spin(0.6)

        send(0, 6)
        arena.publish(String(data=ARENA.to_json()))  # the same again: nothing changes
        send(6, 4)
        before = summaries[-1]["n_frames"]
        bigger = Arena(**{**ARENA.to_dict(), "tracer_diameter_m": 0.04})
        arena.publish(String(data=bigger.to_json()))
        graph.spin(0.5)
        send(10, 5)
        graph.stop("analysis")
    assert before == 10
    assert summaries[-1]["n_frames"] == 5
    assert sizes[:10] == [4.0] * 10 and sizes[-5:] == [3.0] * 5
    assert graph.log("analysis").count("a new /arena: starting a new analysis") == 1


def test_results_are_held_until_a_recorder_subscribes(tmp_path):
    """With wait_for_subscribers, the node takes its inputs only once its results have a
    subscriber (the launch files' recorder), so a source that waits for it loses nothing.
    Without, it takes them at once and results go to whoever listens."""
    from ros_graph import publish_frames

    reliable = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
    with Graph(tmp_path) as graph:
        graph.start("analysis", "analysis_node", reliable=True, wait_for_subscribers=1)
        probe = graph.listener()
        assert graph.spin_until(lambda: probe.count_publishers("/analysis/mean_cluster_size"), 30)
        graph.spin(2.0)
        assert probe.count_subscribers("/chain") == 0  # no results subscriber yet: no inputs
        got = publish_frames(graph, arena_qos=reliable, frames_qos=reliable, listen_first=True)
        assert graph.stop("analysis") == 0, graph.log("analysis")
    assert got == [1.5] * 5
    with Graph(tmp_path) as graph:  # without: inputs at once, results to whoever listens
        graph.start("analysis", "analysis_node", reliable=True, wait_for_subscribers=0)
        got = publish_frames(graph, arena_qos=reliable, frames_qos=reliable, listen_first=False)
        assert graph.stop("analysis") == 0, graph.log("analysis")
    assert got == []
