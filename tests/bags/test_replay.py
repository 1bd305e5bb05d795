"""The replay node: live analysis of a replayed bag equals ``reprocess`` of the same bag; timing,
rate, start offset, loop and /clock; a bad bag is one line."""

import json
import subprocess
import time

import numpy as np
import pytest
from filament_lab_bags import cdr
from ros_graph import Graph, executable
from support import (
    LIVE_SCALARS,
    assert_live_scalars_equal,
    assert_one_line_error,
    read_with_rosbags,
    reprocessed,
)

pytest.importorskip("rclpy")


@pytest.mark.parametrize("bag", ["growth.mcap", "alone"])
def test_analysis_of_a_replay_equals_reprocess(tmp_path, reference, bag):
    recorded = tmp_path / "analysis_bag"
    with Graph(tmp_path) as graph:
        wanted = [f"/analysis/{n}" for n in (*LIVE_SCALARS, "persistence_length_m",
                                              "sweep_width_m", "t_star_s", "summary")]
        graph.start("recorder", "recorder", output=recorded, discovery_period_s=0.2,
                    topics=wanted)
        graph.start("analysis", "analysis_node", reliable=True, queue_depth=1000,
                    refresh_period_s=0.2, window_frames=100000, max_W_windows=100000)
        assert graph.wait_for_subscribers(wanted), graph.log("recorder")
        graph.start("replay", "replay", bag=reference / bag, rate=8.0, wait_for_subscribers=1)
        assert graph.wait("replay", timeout=60) == 0, graph.log("replay")
        time.sleep(1.5)
        assert graph.stop("analysis") == 0, graph.log("analysis")
        assert graph.stop("recorder") == 0, graph.log("recorder")
    _, _, messages = read_with_rosbags(recorded)
    rows, summary = reprocessed(reference / bag, tmp_path / "offline")
    assert_live_scalars_equal(messages, rows)
    for name, key in (("sweep_width_m", "W_m"), ("t_star_s", "t_star"),
                      ("persistence_length_m", "lp_m")):
        if summary[key] is None:
            assert f"/analysis/{name}" not in messages
        else:
            assert messages[f"/analysis/{name}"][-1].data == pytest.approx(summary[key],
                                                                           rel=1e-9), name
    assert json.loads(messages["/analysis/summary"][-1].data)["n_frames"] == summary["n_frames"]


def test_rate_offset_clock_and_loop(tmp_path, reference):
    from geometry_msgs.msg import PoseArray
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from rosgraph_msgs.msg import Clock
    from std_msgs.msg import String

    reliable = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
    got = {"chain": [], "clock": [], "arena": []}
    with Graph(tmp_path) as graph:
        node = graph.listener()
        node.create_subscription(PoseArray, "/chain", lambda d: got["chain"].append(
            (time.monotonic(), cdr.pose_array_xy(d)[0])), reliable, raw=True)
        # wait_for_subscribers counts /chain's and /tracers' (it waited its 10 s without).
        node.create_subscription(PoseArray, "/tracers", lambda _d: None, reliable, raw=True)
        node.create_subscription(Clock, "/clock", lambda m: got["clock"].append(
            m.clock.sec * 10**9 + m.clock.nanosec), reliable)
        node.create_subscription(String, "/arena", lambda m: got["arena"].append(m.data),
                                 QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        # glide: 160 frames over 15.9 s; from 8 s on at 4× takes about 2 s.
        graph.start("replay", "replay", bag=reference / "glide", rate=4.0, start_offset=8.0,
                    wait_for_subscribers=1)
        assert graph.wait("replay", timeout=60) == 0, graph.log("replay")
        # The latched /arena from before the offset counts: 80 /chain, 80 /tracers, 1 /arena.
        log = graph.log("replay")
        assert "replay: published 161 messages" in log and "fewer than" not in log, log
        graph.spin(0.5)
        stamps = [s for _, s in got["chain"]]
        assert stamps == [k * 100_000_000 for k in range(80, 160)]
        assert len(got["arena"]) == 1 and json.loads(got["arena"][0])["system"]
        wall = got["chain"][-1][0] - got["chain"][0][0]
        assert 7.9 / 4 * 0.7 < wall < 7.9 / 4 * 1.5, wall
        clock = np.array(got["clock"])
        assert clock[0] >= 8 * 10**9 and np.all(np.diff(clock) > 0)
        assert set(stamps) <= set(clock.tolist())
        got["chain"].clear()
        graph.start("loop", "replay", bag=reference / "alone", rate=10.0, loop=True)
        assert graph.spin_until(lambda: len(got["chain"]) > 150, 30)  # more than the 120 frames
        assert graph.procs["loop"].poll() is None
        assert graph.stop("loop") == 0


def test_a_bad_bag_is_one_line(tmp_path):
    (tmp_path / "empty").mkdir()
    with Graph(tmp_path) as graph:
        for bag, words in ((tmp_path / "missing", "no such file"),
                           (tmp_path / "empty", "not a bag")):
            proc = subprocess.run([executable("replay"), "--ros-args", "-p", f"bag:={bag}"],
                                  env=graph.env, capture_output=True, text=True, timeout=60)
            assert_one_line_error(proc, words)
        proc = subprocess.run([executable("replay")], env=graph.env, capture_output=True,
                              text=True, timeout=60)
        assert_one_line_error(proc, "bag")


def test_topics_replays_only_those(tmp_path, reference):
    """`topics`: /chain and /arena only; no /tracers goes out, every /chain does. A topic the
    bag does not hold is named in one warning."""
    from geometry_msgs.msg import PoseArray
    from rclpy.qos import QoSProfile, ReliabilityPolicy

    reliable = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
    got = {"/chain": 0, "/tracers": 0}
    with Graph(tmp_path) as graph:
        node = graph.listener()
        for topic in got:
            node.create_subscription(PoseArray, topic,
                                     lambda _d, t=topic: got.__setitem__(t, got[t] + 1),
                                     reliable, raw=True)
        graph.start("replay", "replay", bag=reference / "glide", rate=20.0,
                    topics=["/chain", "/arena", "/nothing"], wait_for_subscribers=1)
        assert graph.wait("replay", timeout=60) == 0, graph.log("replay")
        graph.spin(0.5)
    assert got == {"/chain": 160, "/tracers": 0}, got
    assert "/nothing" in graph.log("replay")
