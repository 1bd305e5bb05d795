"""The recorder node: live simulation and analysis into MCAP; clean close on SIGINT and SIGTERM,
at most a second lost to kill -9, and never an overwrite."""

import csv
import signal
import time

import pytest
from filament_lab_bags import cdr
from ros_graph import Graph
from support import (
    assert_live_scalars_equal,
    assert_one_line_error,
    read_with_rosbags,
    reprocessed,
    run_cli,
)

pytest.importorskip("rclpy")

SIM = dict(preset="paper", n_tracers=150, duration=4.0, record_every=0.1,
           wait_for_subscribers=2)


def test_sim_analysis_recorder_equals_offline_reprocess(tmp_path):
    bag = tmp_path / "live"
    with Graph(tmp_path) as graph:
        graph.start("recorder", "recorder", output=bag, discovery_period_s=0.2)
        graph.start("analysis", "analysis_node", reliable=True, queue_depth=1000,
                    refresh_period_s=0.3, window_frames=100000, max_W_windows=100000)
        assert graph.wait_for_subscribers([f"/analysis/{n}" for n in (
            "mean_cluster_size", "n_clusters", "mean_radius_m", "persistence_length_m")])
        graph.start("sim", "sim_node", **SIM)
        assert graph.wait("sim", timeout=120) == 0, graph.log("sim")
        time.sleep(1.5)
        assert graph.stop("analysis") == 0, graph.log("analysis")
        assert graph.stop("recorder") == 0, graph.log("recorder")
    assert (bag / "metadata.yaml").is_file()
    types, _, msgs = read_with_rosbags(bag)
    assert types["/chain"] == "geometry_msgs/msg/PoseArray"
    assert types["/analysis/markers"] == "visualization_msgs/msg/MarkerArray"
    assert len(msgs["/arena"]) == 1 and len(msgs["/chain"]) == len(msgs["/tracers"]) == 41
    assert len(msgs["/clock"]) == 41
    rows, summary = reprocessed(bag, tmp_path / "offline")
    assert len(rows) == 41
    assert_live_scalars_equal(msgs, rows)
    assert msgs["/analysis/persistence_length_m"][-1].data == pytest.approx(summary["lp_m"],
                                                                            rel=1e-9)


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_signals_close_the_bag(tmp_path, sig):
    bag = tmp_path / "bag"
    with Graph(tmp_path) as graph:
        graph.start("recorder", "recorder", output=bag, topics=["/chain", "/tracers", "/arena"])
        graph.start("sim", "sim_node", **{**SIM, "duration": 0.0, "wait_for_subscribers": 1,
                                          "real_time_factor": 2.0})
        node = graph.listener()
        # The graph: both nodes, and the contract topics with their types.
        contract = {"/chain", "/tracers", "/arena", "/clock"}
        assert graph.spin_until(lambda: {"sim_node", "recorder"} <= set(node.get_node_names())
                                and contract <= set(dict(node.get_topic_names_and_types())),
                                30), node.get_node_names()
        topics = dict(node.get_topic_names_and_types())
        assert topics["/chain"] == topics["/tracers"] == ["geometry_msgs/msg/PoseArray"]
        assert topics["/arena"] == ["std_msgs/msg/String"]
        assert topics["/clock"] == ["rosgraph_msgs/msg/Clock"]
        # Frames flowing, however long the sim's start took (a fixed 3 s once saw one frame on
        # a loaded clean-clone run): the recorder, subscribed first, has them too.
        from geometry_msgs.msg import PoseArray
        from rclpy.qos import QoSProfile, ReliabilityPolicy

        seen = []
        node.create_subscription(PoseArray, "/chain", seen.append,
                                 QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE),
                                 raw=True)
        assert graph.spin_until(lambda: len(seen) >= 10, 60), graph.log("sim")
        assert graph.stop("recorder", sig) == 0, graph.log("recorder")
        graph.stop("sim")
    types, _, msgs = read_with_rosbags(bag)  # needs the footer, index and metadata.yaml
    assert set(types) == {"/chain", "/tracers", "/arena"}
    assert len(msgs["/chain"]) >= 5


def test_kill9_loses_at_most_the_last_second(tmp_path):
    """Frames of 50 tracers are about 3 kB, so rosbags' 1 MiB chunk would hold all of the
    60-odd frames recorded before the kill: without the writer's one-second flush the bag keeps
    none of them (a no-op flush, put in, leaves a file with no MCAP data in it). With 600
    tracers the chunk filled by itself every 30 frames, and the test passed with the flush
    broken."""
    from geometry_msgs.msg import PoseArray
    from rclpy.qos import QoSProfile, ReliabilityPolicy

    bag = tmp_path / "bag"
    seen = []
    with Graph(tmp_path) as graph:
        listener = graph.listener()
        listener.create_subscription(
            PoseArray, "/chain", lambda data: seen.append((time.monotonic(),
                                                           cdr.pose_array_xy(data)[0])),
            QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE), raw=True)
        graph.start("recorder", "recorder", output=bag, discovery_period_s=0.2)
        graph.start("sim", "sim_node", **{**SIM, "duration": 0.0, "wait_for_subscribers": 2,
                                          "real_time_factor": 2.0, "n_tracers": 50})
        assert graph.spin_until(lambda: len(seen) > 60, 60), graph.log("sim")
        killed_at = time.monotonic()
        graph.stop("recorder", signal.SIGKILL)
        graph.stop("sim")
    assert not (bag / "metadata.yaml").exists()
    out = tmp_path / "out"
    proc = run_cli("reprocess", bag, "--out", out)
    assert proc.returncode == 0, proc.stderr
    with (out / "timeseries.csv").open() as f:
        recorded = len(list(csv.DictReader(f)))
    older = sum(1 for t, _ in seen if t < killed_at - 1.0)
    assert recorded >= older > 30, (recorded, older, len(seen))


def test_an_existing_output_is_refused(tmp_path):
    import subprocess

    from ros_graph import executable

    (tmp_path / "bag").mkdir()
    with Graph(tmp_path) as graph:
        proc = subprocess.run([executable("recorder"), "--ros-args", "-p",
                               f"output:={tmp_path / 'bag'}"], env=graph.env,
                              capture_output=True, text=True, timeout=60)
    assert_one_line_error(proc, "exists; the recorder never overwrites a bag: give another "
                                "output:=")
    assert "--force" not in proc.stderr  # the recorder has no such option
    assert list((tmp_path / "bag").iterdir()) == []
