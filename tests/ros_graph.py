"""Starting real nodes in tests: a private ROS domain on localhost, processes, a listener.

Each :class:`Graph` gets its own ``ROS_DOMAIN_ID`` (so tests, also those of parallel pytest-xdist
workers, cannot hear each other), ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` and a ``ROS_HOME``
under the
test's tmp_path; every process it starts is its own process group and is stopped by PID.
"""

from __future__ import annotations

import itertools
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

_DOMAINS = itertools.count()


def _domain() -> int:
    """A ROS_DOMAIN_ID of this test process's own: pytest-xdist workers (gw0, gw1, …) take
    disjoint ranges of 30 in 110…229 (localhost discovery allows up to 232), so concurrent
    tests never share a domain; successive graphs of one worker cycle through its range."""
    worker = os.environ.get("PYTEST_XDIST_WORKER", "gw0")
    index = int(worker[2:]) if worker[2:].isdigit() else 0
    return 110 + 30 * (index % 4) + next(_DOMAINS) % 30


def executable(name: str) -> str:
    """A console script of the venv the tests run in."""
    return str(Path(sys.executable).with_name(name))


class Graph:
    """Processes and an in-test listener node on a private ROS domain.

    Args:
        tmp_path: Where logs and ROS_HOME go.
        env: The environment to start from (default this process's), e.g. one with the real
            ``ros2`` command line sourced (tests/ros2_cli.py).
    """

    def __init__(self, tmp_path: Path, env: dict[str, str] | None = None):
        self.tmp_path = tmp_path
        self.domain = str(_domain())
        self.env = dict(os.environ if env is None else env, ROS_DOMAIN_ID=self.domain,
                        ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
                        ROS_HOME=str(tmp_path / "ros"), RCUTILS_LOGGING_BUFFERED_STREAM="0",
                        PYTHONUNBUFFERED="1")
        self.procs: dict[str, subprocess.Popen] = {}
        self.logs: dict[str, Path] = {}
        self._context = None
        self.node = None
        self.executor = None

    def start(self, name: str, exe: str, **params: Any) -> subprocess.Popen:
        """Start console script ``exe`` with ROS parameters; its output goes to a log file."""
        args = [executable(exe), "--ros-args"]
        for key, value in params.items():
            if key == "params_file":
                args += ["--params-file", str(value)]
                continue
            if isinstance(value, bool):
                value = str(value).lower()
            elif isinstance(value, (list, tuple)):
                value = "[" + ",".join(map(str, value)) + "]"
            args += ["-p", f"{key}:={value}"]
        return self.start_command(name, args)

    def start_command(self, name: str, args: list[str]) -> subprocess.Popen:
        """Start any command in its own process group; its output goes to a log file."""
        log = self.tmp_path / f"{name}.log"
        self.logs[name] = log
        proc = subprocess.Popen(args, env=self.env, stdout=log.open("w"),
                                stderr=subprocess.STDOUT, start_new_session=True)
        self.procs[name] = proc
        return proc

    def log(self, name: str) -> str:
        """Everything process ``name`` has written so far."""
        return self.logs[name].read_text()

    def stop(self, name: str, sig: int = signal.SIGINT, timeout: float = 20) -> int:
        """Signal a process group and return its exit status."""
        proc = self.procs[name]
        if proc.poll() is None:
            os.killpg(proc.pid, sig)
        return proc.wait(timeout=timeout)

    def wait(self, name: str, timeout: float = 120) -> int:
        """Wait for a process to exit by itself (spinning the listener meanwhile)."""
        proc = self.procs[name]
        end = time.monotonic() + timeout
        while proc.poll() is None and time.monotonic() < end:
            self.spin(0.05)
        return proc.wait(timeout=1)

    def listener(self) -> Any:
        """An rclpy node in this process, on the graph's domain."""
        import rclpy
        from rclpy.executors import SingleThreadedExecutor

        if self.node is None:
            os.environ["ROS_DOMAIN_ID"] = self.domain
            os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
            self._context = rclpy.Context()
            rclpy.init(context=self._context, domain_id=int(self.domain))
            self.node = rclpy.create_node("test_listener", context=self._context)
            self.executor = SingleThreadedExecutor(context=self._context)
            self.executor.add_node(self.node)
        return self.node

    def spin(self, seconds: float) -> None:
        """Spin the listener (if any) for ``seconds``."""
        if self.executor is None:
            time.sleep(seconds)
            return
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=min(0.02, max(end - time.monotonic(), 0)))

    def spin_until(self, done: Callable[[], bool], timeout: float) -> bool:
        """Spin until ``done()`` or ``timeout`` s."""
        end = time.monotonic() + timeout
        while time.monotonic() < end and not done():
            self.spin(0.05)
        return done()

    def wait_for_subscribers(self, topics: list[str], count: int = 1, *,
                             timeout: float = 30, settle: float = 1.0) -> bool:
        """Spin until every topic has ``count`` subscribers in the graph, then ``settle`` s
        more (a subscription seen in the graph is matched by publishers a moment later)."""
        node = self.listener()
        ok = self.spin_until(lambda: all(node.count_subscribers(t) >= count for t in topics),
                             timeout)
        self.spin(settle)
        return ok

    def close(self) -> None:
        """Stop everything still running and shut the listener down."""
        for proc in self.procs.values():
            if proc.poll() is None:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait(timeout=10)
        if self.node is not None:
            self.executor.shutdown()
            self.node.destroy_node()
            self._context.try_shutdown()
            self.node = None

    def __enter__(self) -> Graph:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def publish_frames(graph: Graph, *, arena_qos, frames_qos, n: int = 5,
                   listen_first: bool = True) -> list:
    """An in-test source for analysis_node: /arena with ``arena_qos`` once it subscribes, then
    ``n`` frames (every 0.1 s) of three tracers, a touching pair and a single (⟨s⟩ = 1.5), and
    a straight 4-bead filament moving along x; the ⟨s⟩ values analysis_node publishes back
    (listened to from the start, or with ``listen_first=False`` only after the frames)."""
    import numpy as np
    from filament_lab_bags import cdr
    from filament_lab_bags.contract import Arena
    from geometry_msgs.msg import PoseArray
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from std_msgs.msg import Float64, String

    node = graph.listener()
    got: list[float] = []

    def listen() -> None:
        node.create_subscription(Float64, "/analysis/mean_cluster_size",
                                 lambda m: got.append(m.data),
                                 QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE))

    if listen_first:
        listen()
    arena = node.create_publisher(String, "/arena", arena_qos)
    chain = node.create_publisher(PoseArray, "/chain", frames_qos)
    tracers = node.create_publisher(PoseArray, "/tracers", frames_qos)
    assert graph.spin_until(lambda: arena.get_subscription_count() >= 1
                            and tracers.get_subscription_count() >= 1, 30)
    graph.spin(1.0)
    arena.publish(String(data=Arena(
        system="robot", arena_diameter_m=1.0, tracer_diameter_m=0.02, n_tracers=3,
        bead_diameter_m=0.05, n_beads=4, contour_length_m=0.15).to_json()))
    graph.spin(0.5)
    xy = np.array([[0.0, 0.0], [0.021, 0.0], [0.3, 0.3]])  # a pair and a single: ⟨s⟩ = 1.5
    beads = np.column_stack([np.arange(4) * 0.05 - 0.4, np.zeros(4)])
    for k in range(n):
        stamp = (k + 1) * 10**8
        tracers.publish(cdr.serialize_pose_array(stamp, xy))
        chain.publish(cdr.serialize_pose_array(stamp, beads + [0.01 * k, 0]))
        graph.spin(0.1)
    if not listen_first:
        listen()
    graph.spin_until(lambda: len(got) >= n, 10)
    return got
