"""Each launch file through the real `ros2 launch`, with `ros2 topic` and `ros2 param` watching
(helpers in tests/ros2_cli_steps.py; colcon and `ros2 run` are in test_ros2_cli.py)."""

from __future__ import annotations

import json
import re

import pytest
import yaml
from ros2_cli_steps import (
    ANALYSIS_TOPICS,
    LATCHED,
    assert_clean_launch,
    assert_closed_bag,
    echo_once,
    interrupt,
    paced_rate,
    ros2_param,
    ros2_params,
    wait_for_topics,
)
from ros_graph import Graph
from support import REFERENCE


def test_sim_launch(ros2, tmp_path):
    """sim.launch.py: the contract and /analysis topics, param get/set on its three nodes,
    and Ctrl-C leaves a closed bag. The worm preset (120 tracers) keeps the pacing test light:
    the paper preset at 8 τ̃/s fell to 1.2 frames/s on two cores shared with the camera tests.
    real_time_factor counts simulated seconds (τ̃ × 3.4 s here) per wall second, and a frame
    comes every 0.5 τ̃: 6.8 gives 4 frames/s, 13.6 gives 8."""
    bag = tmp_path / "sim-bag"
    with Graph(tmp_path, env=ros2) as graph:
        graph.start_command("launch", ["ros2", "launch", "filament_lab_bringup", "sim.launch.py",
                                       "preset:=worm", "real_time_factor:=6.8",
                                       f"output:={bag}"])
        wanted = {"/chain", "/tracers", "/arena", "/clock"} | ANALYSIS_TOPICS
        seen = wait_for_topics(graph, wanted)
        assert wanted <= seen, (wanted - seen, graph.log("launch")[-2000:])
        arena = json.loads(echo_once(graph, "/arena", *LATCHED)["data"])
        assert arena["system"] == "sim" and arena["n_tracers"] == 120
        assert echo_once(graph, "/analysis/mean_cluster_size")["data"] >= 1.0
        paced_rate(graph, "/chain", 3, 5, log="launch")
        got = ros2_params(graph, ("get", "/sim_node", "kappa"),
                      ("get", "/analysis_node", "use_sim_time"), ("get", "/recorder", "output"),
                      ("set", "/sim_node", "kappa", "3.0"),
                      ("set", "/analysis_node", "marker_period_s", "0.5"),
                      ("set", "/recorder", "flush_every_s", "2.0"),
                      ("set", "/sim_node", "use_sim_time", "true"),
                      ("set", "/sim_node", "real_time_factor", "13.6"),
                      ("set", "/sim_node", "kapa", "3.0"))
        assert "Double value is: 1.0" in got[0], got
        assert "Boolean value is: True" in got[1], got
        assert f"String value is: {bag}" in got[2], got
        assert "read at start-up" in got[3], got
        assert "this node publishes /clock; it does not follow one" in got[6], got
        assert all("Set parameter successful" in g for g in (*got[4:6], got[7])), got
        # A typo gets the nearest name (rclpy's own reason was "undeclared parameter(s): []").
        assert "sim_node has no parameter 'kapa'; did you mean 'kappa'?" in got[8], got
        paced_rate(graph, "/chain", 6.5, 9.5, log="launch")
        code, log = interrupt(graph, "launch")
    assert_clean_launch(code, log, ["recorder", "analysis_node", "sim_node"])
    assert_closed_bag(bag)


def test_sim_launch_with_a_duration_ends_by_itself_with_every_frame_recorded(ros2, tmp_path):
    """The source's end shuts the launch down; the recorder, which the simulation waits for,
    holds every frame and the analysis of every frame (a recorder used to miss the first
    seconds: it looked for topics on /clock's time, which had not started)."""
    from rosbags.highlevel import AnyReader

    bag = tmp_path / "sim-bag"
    with Graph(tmp_path, env=ros2) as graph:
        graph.start_command("launch", ["ros2", "launch", "filament_lab_bringup", "sim.launch.py",
                                       "duration:=20.0", "real_time_factor:=10.0",
                                       f"output:={bag}"])
        code = graph.wait("launch", timeout=180)
        log = graph.log("launch")
    assert_clean_launch(code, log, ["recorder", "analysis_node", "sim_node"])
    assert "fewer than" not in log and "sim_node: published 21 frames" in log, log[-3000:]
    with AnyReader([bag]) as reader:
        topics = [c.topic for c, _, _ in reader.messages()]
    for topic in ("/chain", "/tracers", "/clock", "/analysis/mean_cluster_size"):
        assert topics.count(topic) == 21, (topic, topics.count(topic))


def test_a_node_that_fails_at_start_stops_the_launch(ros2, tmp_path):
    with Graph(tmp_path, env=ros2) as graph:
        graph.start_command("launch", ["ros2", "launch", "filament_lab_bringup", "sim.launch.py",
                                       "preset:=nonsense", f"output:={tmp_path / 'bag'}"])
        graph.wait("launch", timeout=120)
        log = graph.log("launch")
    assert "sim_node: error: parameter preset must be one of paper, robot" in log, log[-3000:]
    assert "Traceback" not in log
    for node in ("recorder", "analysis_node"):
        assert re.search(rf"\[{node}-\d+\]: process has finished cleanly", log), log[-3000:]


def _start_arena_launch(graph: Graph, tmp_path, video: str, *extra: str):
    """A 60-frame robot video rendered to ``tmp_path / video`` and arena.launch.py started on
    it, recording to ``tmp_path / "arena-bag"``; the render's truth and the bag's path."""
    from render_arena import render

    truth = render(tmp_path / video, n_frames=60)
    config = tmp_path / "robot.yaml"
    config.write_text(yaml.safe_dump(truth.config))
    bag = tmp_path / "arena-bag"
    graph.start_command("launch", [
        "ros2", "launch", "filament_lab_bringup", "arena.launch.py", "system:=robot",
        f"track_config:={config}", f"source:={tmp_path / video}", f"output:={bag}", *extra])
    return truth, bag


def test_arena_launch_on_a_video(ros2, tmp_path):
    """arena.launch.py with a video file as ``source``: the tracker's topics and the analysis,
    param get/set on its three nodes, Ctrl-C leaves a closed bag."""
    with Graph(tmp_path, env=ros2) as graph:
        # the file stands for a camera: read again at its end
        truth, bag = _start_arena_launch(graph, tmp_path, "arena.avi", "source_kind:=live")
        wanted = {"/chain", "/tracers", "/arena", "/tracker/image"} | ANALYSIS_TOPICS
        seen = wait_for_topics(graph, wanted)
        assert wanted <= seen, (wanted - seen, graph.log("launch")[-2000:])
        paced_rate(graph, "/tracers", 5, float("inf"), log="launch")
        arena = json.loads(echo_once(graph, "/arena", *LATCHED)["data"])
        assert arena["system"] == "robot" and arena["n_tracers"] == len(truth.tracers_px)
        got = ros2_params(graph, ("get", "/tracker_node", "source"),
                      ("set", "/tracker_node", "annotate", "false"),
                      ("get", "/analysis_node", "window_frames"),
                      ("set", "/recorder", "depth", "5"))
        assert got[0].endswith("arena.avi"), got
        assert "Set parameter successful" in got[1], got
        assert "Integer value is: 200" in got[2], got
        assert "read at start-up" in got[3], got
        code, log = interrupt(graph, "launch")
    assert_clean_launch(code, log, ["recorder", "analysis_node", "tracker_node"])
    assert_closed_bag(bag)


def test_replay_launch_on_a_reference_bag(ros2, tmp_path):
    """replay.launch.py on a reference bag, looping and recorded: the replayed and /analysis
    topics, param get/set on replay, analysis and recorder, Ctrl-C leaves a closed bag."""
    bag = tmp_path / "replay-bag"
    with Graph(tmp_path, env=ros2) as graph:
        graph.start_command("launch", [
            "ros2", "launch", "filament_lab_bringup", "replay.launch.py",
            f"bag:={REFERENCE / 'glide'}", "loop:=true", "record:=true", f"output:={bag}"])
        wanted = {"/chain", "/tracers", "/arena", "/clock"} | ANALYSIS_TOPICS
        seen = wait_for_topics(graph, wanted)
        assert wanted <= seen, (wanted - seen, graph.log("launch")[-2000:])
        paced_rate(graph, "/chain", 7.5, 12.5, log="launch")  # the bag's 10 frames/s
        got = ros2_params(graph, ("get", "/replay", "rate"),
                      ("get", "/analysis_node", "reliable"), ("get", "/recorder", "output"),
                      ("set", "/replay", "rate", "-1.0"))
        assert "Double value is: 1.0" in got[0], got
        assert "Boolean value is: True" in got[1], got
        assert f"String value is: {bag}" in got[2], got
        assert "must be positive" in got[3], got
        assert "Set parameter successful" in ros2_param(graph, "set", "/replay", "rate", "3.0")
        paced_rate(graph, "/chain", 22.5, 37.5, log="launch", window=60)
        code, log = interrupt(graph, "launch")
    assert_clean_launch(code, log, ["recorder", "analysis_node", "replay"])
    assert_closed_bag(bag)


@pytest.mark.parametrize("mode", ["drop", "remap"])
def test_a_replayed_and_recorded_bag_holds_each_topic_once_per_frame(ros2, tmp_path, mode):
    """The live reference bag holds its own /analysis/*. Replayed through replay.launch.py and
    recorded, the new bag used to carry every /analysis topic twice per frame (the recorded
    one and the new analysis node's); now the recorded ones are left out, or go under
    /recorded/analysis/… with recorded_analysis:=remap, and the log says which."""
    from collections import Counter

    from rosbags.highlevel import AnyReader

    bag = tmp_path / "replayed"
    with Graph(tmp_path, env=ros2) as graph:
        graph.start_command("launch", [
            "ros2", "launch", "filament_lab_bringup", "replay.launch.py",
            f"bag:={REFERENCE / 'live'}", "record:=true", f"output:={bag}",
            f"recorded_analysis:={mode}"])
        code = graph.wait("launch", timeout=180)
        log = graph.log("launch")
    assert_clean_launch(code, log, ["recorder", "analysis_node", "replay"])
    assert "the bag's recorded /analysis/*" in log, log[-3000:]
    with AnyReader([bag]) as reader:
        counts = Counter(c.topic for c, _, _ in reader.messages())
    frames = counts["/chain"]
    assert frames == 41 and counts["/tracers"] == 41, counts
    for topic in ("/analysis/mean_cluster_size", "/analysis/n_clusters",
                  "/analysis/mean_radius_m", "/analysis/cluster_size_histogram"):
        assert counts[topic] == frames, (topic, counts)
        assert counts[f"/recorded{topic}"] == (frames if mode == "remap" else 0), counts


def test_sim_launch_takes_the_sim_parameters_and_refuses_what_it_does_not_declare(ros2, tmp_path):
    """kappa:=3.0 used to be kept by ros2 launch and ignored (the run went on at κ = 1); it is
    now an argument sim_node gets. A typo stops the launch before any node starts, naming the
    nearest argument."""
    with Graph(tmp_path, env=ros2) as graph:
        graph.start_command("launch", ["ros2", "launch", "filament_lab_bringup", "sim.launch.py",
                                       "preset:=worm", "kappa:=3.0", "n_tracers:=50",
                                       "record:=false", "real_time_factor:=5.0"])
        assert wait_for_topics(graph, {"/chain"}) >= {"/chain"}, graph.log("launch")[-2000:]
        arena = json.loads(echo_once(graph, "/arena", *LATCHED)["data"])
        assert arena["kappa"] == 3.0 and arena["n_tracers"] == 50, arena
        code, log = interrupt(graph, "launch")
        graph.start_command("typo", ["ros2", "launch", "filament_lab_bringup", "sim.launch.py",
                                     "kapa:=3.0", f"output:={tmp_path / 'never'}"])
        code = graph.wait("typo", timeout=120)
        log = graph.log("typo")
    assert code != 0 and "this launch file has no argument 'kapa'; did you mean 'kappa'?" in log
    assert "process started" not in log and not (tmp_path / "never").exists(), log[-2000:]


def test_arena_launch_on_a_video_file_ends_with_it(ros2, tmp_path):
    """A 60-frame video through arena.launch.py used to play for ever (1 423 frames in 84 s,
    stamps running on, one long run in the bag). Now the tracker ends at the file's last frame,
    the launch shuts down by itself, and the closed bag holds each frame at most once."""
    from collections import Counter

    from rosbags.highlevel import AnyReader

    with Graph(tmp_path, env=ros2) as graph:
        _, bag = _start_arena_launch(graph, tmp_path, "run1.avi")
        code = graph.wait("launch", timeout=180)
        log = graph.log("launch")
    assert "ended after 60 frame(s) tracked: done" in log, log[-3000:]
    assert_clean_launch(code, log, ["recorder", "analysis_node", "tracker_node"])
    assert_closed_bag(bag)
    with AnyReader([bag]) as reader:
        stamps = Counter(ts for c, ts, _ in reader.messages() if c.topic == "/chain")
    assert 0 < len(stamps) <= 60 and max(stamps.values()) == 1, stamps
