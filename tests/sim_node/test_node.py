"""sim_node: the engine's parameters as ROS parameters, the contract topics, pacing, bad input."""

import json
import subprocess
import time

import numpy as np
import pytest
from filament_lab_bags import cdr
from ros_graph import Graph, executable
from support import assert_one_line_error

pytest.importorskip("rclpy")


def test_publishes_the_contract_topics_paced_and_stamped(tmp_path):
    from geometry_msgs.msg import PoseArray
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from rosgraph_msgs.msg import Clock
    from std_msgs.msg import String

    reliable = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
    got = {"chain": [], "tracers": [], "clock": [], "arena": []}
    with Graph(tmp_path) as graph:
        node = graph.listener()
        for topic in ("chain", "tracers"):
            node.create_subscription(PoseArray, f"/{topic}", lambda d, t=topic: got[t].append(
                (time.monotonic(), *cdr.pose_array_xy(d))), reliable, raw=True)
        node.create_subscription(Clock, "/clock", lambda m: got["clock"].append(
            m.clock.sec * 10**9 + m.clock.nanosec), reliable)
        node.create_subscription(String, "/arena", lambda m: got["arena"].append(m.data),
                                 QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        # kappa as an integer is accepted for a float parameter; 2 τ̃ at 2× real time ≈ 1 s.
        graph.start("sim", "sim_node", preset="robot", kappa=2, n_tracers=30, duration=2.0,
                    record_every=0.1, time_unit_s=1.0, real_time_factor=2.0,
                    wait_for_subscribers=1)
        assert graph.wait("sim", timeout=60) == 0, graph.log("sim")
        graph.spin(0.5)
    arena = json.loads(got["arena"][0])
    assert arena["system"] == "sim" and arena["kappa"] == 2.0 and arena["n_tracers"] == 30
    assert arena["preset"] == "robot" and arena["n_beads"] == 10
    assert len(got["chain"]) == len(got["tracers"]) == 21
    stamps = [s for _, s, _, _ in got["chain"]]
    assert stamps == [round(k * 0.1 * 1e9) for k in range(21)]
    assert got["clock"] == stamps
    assert {f for _, _, f, _ in got["chain"]} == {"arena"}
    assert {xy.shape for *_, xy in got["tracers"]} == {(30, 2)}
    beads = got["chain"][-1][3]
    bond = np.hypot(*np.diff(beads, axis=0).T)
    assert np.allclose(bond, 0.045, rtol=0.1)  # metres: σ = 45 mm at robot scale
    wall = got["chain"][-1][0] - got["chain"][0][0]
    assert 0.7 < wall < 2.0, wall  # paced at 2× (1 s); unpaced it takes a few ms per frame


def test_a_pace_the_engine_cannot_keep_is_said_once_and_every_frame_still_comes(tmp_path):
    """At 10⁵ × real time a 0.1-τ̃ frame is due every microsecond; the engine needs about a
    millisecond a frame. The node says so (at most every 10 s) and publishes every frame."""
    with Graph(tmp_path) as graph:
        graph.start("sim", "sim_node", preset="robot", n_tracers=30, duration=2.0,
                    record_every=0.1, time_unit_s=1.0, real_time_factor=1e5)
        assert graph.wait("sim", timeout=60) == 0, graph.log("sim")
        log = graph.log("sim")
    assert log.count("s behind real_time_factor 100000 (a busy machine") == 1, log
    assert "published 21 frames to t = 2.00 τ̃" in log, log


@pytest.mark.parametrize("params,words", [
    (["preset:=nonsense"], "parameter preset must be one of paper, robot"),
    (["kappa:=-1.0"], "kappa must be non-negative"),
    (["n_tracers:=many"], "parameter n_tracers must be a whole number, got 'many'"),
    (["duration:=-5.0"], "non-negative"),
    (["duration:=1e308"], "duration 1e+308 τ̃ is over 1e308 steps"),  # was OverflowError
    (["n_tracers:=2.5"], "parameter n_tracers must be a whole number, got 2.5"),
    (["topology_args:=oops"], "topology_args must be JSON"),
])
def test_bad_parameters_are_one_line(tmp_path, params, words):
    with Graph(tmp_path) as graph:
        args = [executable("sim_node"), "--ros-args"]
        for p in params:
            args += ["-p", p]
        proc = subprocess.run(args, env=graph.env, capture_output=True, text=True, timeout=60)
    assert_one_line_error(proc, words)


def test_malformed_ros_args_exit_cleanly(tmp_path):
    with Graph(tmp_path) as graph:
        proc = subprocess.run([executable("sim_node"), "--ros-args", "-p", "topology_args:={oops"],
                              env=graph.env, capture_output=True, text=True, timeout=60)
    # rcl logs its own "[ERROR] [rcl]" line before ours.
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert ("sim_node: error: failed to initialize rcl: Couldn't parse parameter override"
            in proc.stderr)


@pytest.mark.parametrize("argv,words", [
    (["--kappa", "3"], "unknown argument(s) --kappa 3: a node's parameters go after --ros-args"),
    (["--ros-args", "-p", "use_sim_time:=true"],
     "use_sim_time:=true is refused: this node publishes /clock"),
])
def test_arguments_it_would_ignore_are_refused(tmp_path, argv, words):
    """rclpy drops arguments outside --ros-args and takes use_sim_time at start: the node ran
    at κ = 1, or on a clock it publishes itself, with exit status 0."""
    with Graph(tmp_path) as graph:
        proc = subprocess.run([executable("sim_node"), *argv], env=graph.env,
                              capture_output=True, text=True, timeout=60)
    assert_one_line_error(proc, words)
