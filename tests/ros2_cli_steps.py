"""Helpers of the tests that drive the real ros2 command line (test_ros2_cli.py,
test_ros2_launch.py): ros2 run/topic/param against a graph, and what a clean launch looks like."""

from __future__ import annotations

import os
import queue
import re
import signal
import subprocess
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import yaml
from ros_graph import Graph

#: The design's executables, as `ros2 pkg executables` lists them.
EXECUTABLES = {("filament_lab_analysis", "analysis_node"), ("filament_lab", "filament-lab"),
               ("filament_lab_bags", "recorder"), ("filament_lab_bags", "replay"),
               ("filament_lab_sim", "sim_node"), ("filament_lab_tracker", "tracker_node")}
#: How `ros2 topic echo` must ask for /arena to get the message latched before it started.
LATCHED = ("--qos-durability", "transient_local", "--qos-reliability", "reliable")
ANALYSIS_TOPICS = {"/analysis/mean_cluster_size", "/analysis/n_clusters",
                   "/analysis/mean_radius_m", "/analysis/cluster_size_histogram",
                   "/analysis/summary"}


def in_graph(graph: Graph, *args: str, timeout: float = 60) -> subprocess.CompletedProcess:
    return subprocess.run(list(args), env=graph.env, capture_output=True, text=True,
                          timeout=timeout)


def ros2_param(graph: Graph, verb: str, node: str, *args: str) -> str:
    """``ros2 param get|set`` (without the daemon, which would outlive the test); its output.
    Discovery of a busy graph can miss the node, so it is asked up to six times (a fresh CI
    machine's four did miss the recorder once)."""
    for _ in range(6):
        proc = in_graph(graph, "ros2", "param", verb, "--no-daemon", "--spin-time", "1.5", node,
                    *args)
        out = (proc.stdout + proc.stderr).strip()
        if "Node not found" not in out:
            return out
    return out


def ros2_params(graph: Graph, *calls: tuple[str, ...]) -> list[str]:
    """Several ``ros2 param`` calls at once (they are independent); their outputs in order."""
    with ThreadPoolExecutor(len(calls)) as pool:
        return list(pool.map(lambda call: ros2_param(graph, *call), calls))


def listed_topics(graph: Graph) -> set[str]:
    proc = in_graph(graph, "ros2", "topic", "list", "--no-daemon", "--spin-time", "2")
    return set(proc.stdout.split())


def topic_hz(graph: Graph, topic: str, reports: int = 3, timeout: float = 40,
             window: int | None = None) -> float | None:
    """The average rate ``ros2 topic hz`` prints in its ``reports``-th report (one a second
    once messages flow; None: none within ``timeout``), over its last ``window`` messages
    (``ros2 topic hz``'s default, 10 000, when None)."""
    proc = subprocess.Popen(["ros2", "topic", "hz", topic,
                             *(["--window", str(window)] if window else [])],
                            env=graph.env, text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            start_new_session=True)
    rates: list[float] = []
    lines: queue.Queue[str] = queue.Queue()
    threading.Thread(target=lambda: [lines.put(x) for x in proc.stdout], daemon=True).start()
    end = time.monotonic() + timeout
    try:
        while len(rates) < reports and time.monotonic() < end:
            try:
                line = lines.get(timeout=0.5)
            except queue.Empty:
                continue
            rates += [float(r) for r in re.findall(r"average rate: ([0-9.]+)", line)]
    finally:
        os.killpg(proc.pid, signal.SIGINT)
        proc.wait(timeout=20)
    return rates[-1] if rates else None


def paced_rate(graph: Graph, topic: str, low: float, high: float, *, log: str,
               tries: int = 3, window: int = 12) -> float:
    """The rate of a paced ``topic`` (Hz), asserted to lie in (``low``, ``high``).

    Measured over its last ``window`` messages from the fifth report of ``ros2 topic hz``, so
    a stall at the start (a first compile in a neighbouring node) drops out; measured again,
    up to ``tries`` times in all, while it stays below ``low`` (two cores shared with other
    test files: a clean-clone CI run once saw 0.96 Hz of 4). A rate above ``high`` fails at
    once: pacing can be slowed by a busy machine but never sped up. The assertion shows each
    rate and the tail of ``log``, where the source says how far behind it fell."""
    rates: list[float | None] = []
    for _ in range(tries):
        rate = topic_hz(graph, topic, reports=5, window=window)
        rates.append(rate)
        if rate is not None and rate > low:
            break
    assert rate is not None and low < rate < high, (rates, graph.log(log)[-3000:])
    return rate


def echo_once(graph: Graph, topic: str, *qos: str) -> dict:
    """The message ``ros2 topic echo --once`` prints, as YAML (asked again while discovery has
    not yet seen the topic's type)."""
    for _ in range(4):
        proc = in_graph(graph, "ros2", "topic", "echo", "--once", "--full-length", "--no-daemon",
                    "--spin-time", "2", "--timeout", "20", *qos, topic, timeout=60)
        if proc.returncode == 0:
            return next(yaml.safe_load_all(proc.stdout))
    raise AssertionError(proc.stdout + proc.stderr)


def wait_for_topics(graph: Graph, topics: set[str], timeout: float = 60) -> set[str]:
    end = time.monotonic() + timeout
    seen: set[str] = set()
    while time.monotonic() < end and not topics <= seen:
        seen = listed_topics(graph)
    return seen


def wait_for_nodes(graph: Graph, names: set[str], timeout: float = 90) -> None:
    """Until the graph has these nodes (a busy machine can take seconds to import one)."""
    node = graph.listener()
    assert graph.spin_until(lambda: names <= set(node.get_node_names()), timeout), names


def interrupt(graph: Graph, name: str) -> tuple[int, str]:
    """Ctrl-C: SIGINT to the process group, as a terminal sends it; exit status and log."""
    code = graph.stop(name, signal.SIGINT, timeout=60)
    return code, graph.log(name)


def assert_clean_launch(code: int, log: str, nodes: list[str]) -> None:
    assert code == 0, log[-3000:]
    assert "Traceback" not in log and "process has died" not in log, log[-3000:]
    for node in nodes:
        assert re.search(rf"\[{node}-\d+\]: process has finished cleanly", log), (node, log[-3000:])


def assert_closed_bag(path: Path) -> None:
    from rosbags.highlevel import AnyReader

    meta = yaml.safe_load((path / "metadata.yaml").read_text())
    assert meta["rosbag2_bagfile_information"]["message_count"] > 0
    with AnyReader([path]) as reader:
        assert {"/chain", "/tracers", "/arena"} <= {c.topic for c in reader.connections}


