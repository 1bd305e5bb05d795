"""Timing helpers for the benchmarks: best of several repeats, ratios in the same run."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

BIN = Path(sys.executable).parent


def best_time(fn: Callable[[], object], *, repeat: int = 5) -> float:
    """Fastest wall time of ``repeat`` calls (s), after one warm-up call."""
    fn()
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


def ros_env(domain: int, home: Path) -> dict[str, str]:
    """The environment of a benchmark's nodes: a private ROS domain on localhost, ROS_HOME
    (logs) under ``home``. Also applied to this process, for an in-process rclpy node."""
    values = {"ROS_DOMAIN_ID": str(domain), "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}
    os.environ.update(values)
    return dict(os.environ, **values, ROS_HOME=str(home / "ros"))


def start_node(cmd: list[str], *, env: dict[str, str], log: Path | None = None,
               params: tuple[str, ...] = ()) -> subprocess.Popen:
    """Start ``cmd`` (a console script of this venv by name, or a full command) with
    ``--ros-args -p`` for each of ``params``, in its own process group."""
    if len(cmd) == 1:
        cmd = [str(BIN / cmd[0])]
    if params:
        cmd = [*cmd, "--ros-args", *[a for p in params for a in ("-p", p)]]
    out = log.open("w") if log is not None else subprocess.DEVNULL
    return subprocess.Popen(cmd, env=env, stdout=out, stderr=subprocess.STDOUT,
                            start_new_session=True)


def stop_nodes(procs: list[subprocess.Popen], *, timeout_s: float = 30) -> None:
    """SIGINT each process group still running, then wait for all."""
    for proc in procs:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGINT)
    for proc in procs:
        proc.wait(timeout=timeout_s)
