"""The live tracker_node: real process, real topics, a source that goes away and comes back."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from bags import cdr
from render_arena import render

rclpy = pytest.importorskip("rclpy")


def _spin_until(node, executor, done, timeout):
    end = time.monotonic() + timeout
    while time.monotonic() < end and not done():
        executor.spin_once(timeout_sec=0.05)
    return done()


def test_node_publishes_and_survives_a_lost_source(tmp_path, monkeypatch):
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import DurabilityPolicy, QoSProfile, qos_profile_sensor_data
    from sensor_msgs.msg import Image
    from std_msgs.msg import String
    from geometry_msgs.msg import PoseArray

    truth = render(tmp_path / "camera.avi", n_frames=40)
    (tmp_path / "robot.yaml").write_text(yaml.safe_dump(truth.config))
    domain = str(60 + os.getpid() % 40)
    env = dict(os.environ, ROS_DOMAIN_ID=domain, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
               ROS_HOME=str(tmp_path / "ros"), RCUTILS_LOGGING_BUFFERED_STREAM="0")
    log = (tmp_path / "node.log").open("w")
    node_proc = subprocess.Popen(
        [str(Path(sys.executable).with_name("tracker_node")), "--ros-args",
         "-p", f"config:={tmp_path / 'robot.yaml'}", "-p", f"source:={tmp_path / 'camera.avi'}",
         "-p", "reconnect_max_s:=0.5"],
        env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    monkeypatch.setenv("ROS_DOMAIN_ID", domain)
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        listener = rclpy.create_node("listener", context=context)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(listener)
        got = {"tracers": [], "chain": [], "arena": [], "image": []}
        listener.create_subscription(PoseArray, "/tracers", lambda m: got["tracers"].append(m),
                                     qos_profile_sensor_data, raw=True)
        listener.create_subscription(PoseArray, "/chain", lambda m: got["chain"].append(m),
                                     qos_profile_sensor_data, raw=True)
        listener.create_subscription(
            String, "/arena", lambda m: got["arena"].append(m.data),
            QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        listener.create_subscription(Image, "/tracker/image", lambda m: got["image"].append(m),
                                     qos_profile_sensor_data)
        assert _spin_until(listener, executor, lambda: len(got["chain"]) >= 25 and got["image"]
                           and got["arena"], 30), {k: len(v) for k, v in got.items()}
        arena = json.loads(got["arena"][0])
        assert arena["system"] == "robot" and arena["n_tracers"] == len(truth.tracers_px)
        counts = {len(cdr.pose_array_xy(m)[2]) for m in got["tracers"][-10:]}
        assert counts == {len(truth.tracers_px)}
        chains = [cdr.pose_array_xy(m)[2] for m in got["chain"]]
        assert {len(c) for c in chains} == {8}
        # Head first: between consecutive frames (not across the jump when the file restarts)
        # the chain moves towards its first bead.
        signs = []
        for before, after in zip(chains, chains[1:]):
            motion = after.mean(axis=0) - before.mean(axis=0)
            if 0 < np.hypot(*motion) < 0.02:
                signs.append(np.dot(after[0] - after[-1], motion) > 0)
        assert len(signs) >= 10 and np.mean(signs) >= 0.9, signs
        # The camera goes away: the node keeps running and retries, then comes back.
        (tmp_path / "camera.avi").rename(tmp_path / "away.avi")
        _spin_until(listener, executor, lambda: False, 4.0)
        assert node_proc.poll() is None
        before = len(got["tracers"])
        (tmp_path / "away.avi").rename(tmp_path / "camera.avi")
        assert _spin_until(listener, executor, lambda: len(got["tracers"]) > before + 5, 20)
    finally:
        rclpy.shutdown(context=context)
        os.killpg(node_proc.pid, signal.SIGINT)
        try:
            code = node_proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            os.killpg(node_proc.pid, signal.SIGKILL)
            raise
        log.close()
    text = (tmp_path / "node.log").read_text()
    assert "arena found" in text and "reconnecting" in text and "reconnected" in text, text
    assert code == 0 and "Traceback" not in text, text


def test_missing_config_is_one_line(tmp_path):
    env = dict(os.environ, ROS_DOMAIN_ID="99", ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
               ROS_HOME=str(tmp_path))
    proc = subprocess.run([str(Path(sys.executable).with_name("tracker_node"))], env=env,
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2 and "config" in proc.stderr and "Traceback" not in proc.stderr
