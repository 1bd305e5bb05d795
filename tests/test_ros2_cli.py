"""The stack through the real ROS 2 command line: colcon, ros2 run, ros2 launch, topic, param.

Everything runs as on an arena PC (tests/ros2_cli.py): ``colcon build`` and ``colcon test`` of
ros_ws/, ``ros2 pkg executables``, ``ros2 run`` of every executable, and each launch file with
its documented arguments, while ``ros2 topic list/hz/echo`` and ``ros2 param get/set`` look at
the running graph. Ctrl-C is a SIGINT to the launch's process group, as a terminal sends it.
"""

from __future__ import annotations

import json
import os
import queue
import re
import signal
import subprocess
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest
import yaml
from ros2_cli import colcon_workspace, ros2_environment
from ros_graph import Graph
from support import REFERENCE, ROOT

#: The design's executables, as `ros2 pkg executables` lists them.
EXECUTABLES = {("analysis", "analysis_node"), ("bags", "filament-lab"), ("bags", "recorder"),
               ("bags", "replay"), ("sim_node", "sim_node"), ("tracker_node", "tracker_node")}
#: How `ros2 topic echo` must ask for /arena to get the message latched before it started.
LATCHED = ("--qos-durability", "transient_local", "--qos-reliability", "reliable")
ANALYSIS_TOPICS = {"/analysis/mean_cluster_size", "/analysis/n_clusters",
                   "/analysis/mean_radius_m", "/analysis/cluster_size_histogram",
                   "/analysis/summary"}


@pytest.fixture(scope="module")
def ros2(tmp_path_factory) -> dict[str, str]:
    """The environment with ros2 and the colcon install of ros_ws/ sourced."""
    return colcon_workspace(ros2_environment(), tmp_path_factory.mktemp("ros_ws"))


def _cli(graph: Graph, *args: str, timeout: float = 60) -> subprocess.CompletedProcess:
    return subprocess.run(list(args), env=graph.env, capture_output=True, text=True,
                          timeout=timeout)


def _param(graph: Graph, verb: str, node: str, *args: str) -> str:
    """``ros2 param get|set`` (without the daemon, which would outlive the test); its output.
    Discovery of a busy graph can miss the node, so it is asked up to four times."""
    for _ in range(4):
        proc = _cli(graph, "ros2", "param", verb, "--no-daemon", "--spin-time", "1.5", node,
                    *args)
        out = (proc.stdout + proc.stderr).strip()
        if "Node not found" not in out:
            return out
    return out


def _params(graph: Graph, *calls: tuple[str, ...]) -> list[str]:
    """Several ``ros2 param`` calls at once (they are independent); their outputs in order."""
    with ThreadPoolExecutor(len(calls)) as pool:
        return list(pool.map(lambda call: _param(graph, *call), calls))


def _topics(graph: Graph) -> set[str]:
    proc = _cli(graph, "ros2", "topic", "list", "--no-daemon", "--spin-time", "2")
    return set(proc.stdout.split())


def _hz(graph: Graph, topic: str, reports: int = 3, timeout: float = 40) -> float | None:
    """The average rate ``ros2 topic hz`` prints in its ``reports``-th report (one a second
    once messages flow; None: none within ``timeout``)."""
    proc = subprocess.Popen(["ros2", "topic", "hz", topic], env=graph.env, text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            start_new_session=True)
    rates: list[float] = []
    lines: queue.Queue[str] = queue.Queue()
    threading.Thread(target=lambda: [lines.put(x) for x in proc.stdout], daemon=True).start()
    end = time.monotonic() + timeout
    while len(rates) < reports and time.monotonic() < end:
        try:
            line = lines.get(timeout=0.5)
        except queue.Empty:
            continue
        rates += [float(r) for r in re.findall(r"average rate: ([0-9.]+)", line)]
    os.killpg(proc.pid, signal.SIGINT)
    proc.wait(timeout=20)
    return rates[-1] if rates else None


def _echo_once(graph: Graph, topic: str, *qos: str) -> dict:
    """The message ``ros2 topic echo --once`` prints, as YAML (asked again while discovery has
    not yet seen the topic's type)."""
    for _ in range(4):
        proc = _cli(graph, "ros2", "topic", "echo", "--once", "--full-length", "--no-daemon",
                    "--spin-time", "2", "--timeout", "20", *qos, topic, timeout=60)
        if proc.returncode == 0:
            return next(yaml.safe_load_all(proc.stdout))
    raise AssertionError(proc.stdout + proc.stderr)


def _wait_for(graph: Graph, topics: set[str], timeout: float = 60) -> set[str]:
    end = time.monotonic() + timeout
    seen: set[str] = set()
    while time.monotonic() < end and not topics <= seen:
        seen = _topics(graph)
    return seen


def _wait_for_nodes(graph: Graph, names: set[str], timeout: float = 90) -> None:
    """Until the graph has these nodes (a busy machine can take seconds to import one)."""
    node = graph.listener()
    assert graph.spin_until(lambda: names <= set(node.get_node_names()), timeout), names


def _interrupt(graph: Graph, name: str) -> tuple[int, str]:
    """Ctrl-C: SIGINT to the process group, as a terminal sends it; exit status and log."""
    code = graph.stop(name, signal.SIGINT, timeout=60)
    return code, graph.log(name)


def _assert_clean_launch(code: int, log: str, nodes: list[str]) -> None:
    assert code == 0, log[-3000:]
    assert "Traceback" not in log and "process has died" not in log, log[-3000:]
    for node in nodes:
        assert re.search(rf"\[{node}-\d+\]: process has finished cleanly", log), (node, log[-3000:])


def _assert_closed_bag(path: Path) -> None:
    from rosbags.highlevel import AnyReader

    meta = yaml.safe_load((path / "metadata.yaml").read_text())
    assert meta["rosbag2_bagfile_information"]["message_count"] > 0
    with AnyReader([path]) as reader:
        assert {"/chain", "/tracers", "/arena"} <= {c.topic for c in reader.connections}


def test_colcon_test_and_pkg_executables(ros2, tmp_path):
    """`colcon test` runs each package's own tests (every module imports; package.xml declares
    every import) in the colcon install; `ros2 pkg executables` lists the design's names."""
    build = Path(ros2["COLCON_PREFIX_PATH"].split(":")[0]).parent / "build"
    proc = subprocess.run(
        ["colcon", "--log-base", str(tmp_path / "log"), "test", "--build-base", str(build),
         "--install-base", str(build.parent / "install"), "--return-code-on-test-failure"],
        cwd=ROOT / "ros_ws", env=ros2, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout[-4000:] + proc.stderr[-2000:]
    result = subprocess.run(["colcon", "--log-base", str(tmp_path / "log"), "test-result",
                             "--test-result-base", str(build), "--verbose"],
                            cwd=tmp_path, env=ros2, capture_output=True, text=True)
    summary = re.search(r"Summary: (\d+) tests, (\d+) errors, (\d+) failures", result.stdout)
    assert summary and int(summary[1]) >= 8 and summary[2] == summary[3] == "0", result.stdout
    out = subprocess.run(["ros2", "pkg", "executables"], env=ros2, capture_output=True,
                         text=True, timeout=60).stdout
    listed = {tuple(line.split()) for line in out.splitlines() if line.strip()}
    assert EXECUTABLES <= listed, EXECUTABLES - listed


def test_ros2_run_of_every_executable(ros2, tmp_path):
    """`ros2 run` of each executable (tracker_node on a video in the arena launch below); the
    long-running ones answer `ros2 param` and stop on Ctrl-C with exit status 0."""
    with Graph(tmp_path, env=ros2) as graph:
        sim = _cli(graph, "ros2", "run", "sim_node", "sim_node", "--ros-args",
                   "-p", "duration:=0.5", "-p", "record_every:=0.1", timeout=120)
        assert sim.returncode == 0 and "published 6 frames" in sim.stderr, sim.stderr
        typo = _cli(graph, "ros2", "run", "sim_node", "sim_node", "--ros-args",
                    "-p", "kapa:=3.0", timeout=120)
        assert typo.returncode == 2, typo.stderr
        assert typo.stderr.strip().splitlines()[-1] == (
            "sim_node: error: sim_node has no parameter 'kapa'; did you mean 'kappa'?")
        replay = _cli(graph, "ros2", "run", "bags", "replay", "--ros-args",
                      "-p", f"bag:={REFERENCE / 'glide'}", "-p", "rate:=50.0", timeout=120)
        assert replay.returncode == 0 and "replay: published" in replay.stderr, replay.stderr
        tracker = _cli(graph, "ros2", "run", "tracker_node", "tracker_node", timeout=120)
        assert tracker.returncode == 2 and tracker.stderr.strip().splitlines() == [
            "tracker_node: error: parameter 'config' (tracking YAML) is required"], tracker.stderr
        cli = _cli(graph, "ros2", "run", "bags", "filament-lab", "reprocess",
                   str(REFERENCE / "glide"), "--out", str(tmp_path / "report"), timeout=300)
        assert cli.returncode == 0, cli.stderr
        assert json.loads((tmp_path / "report" / "summary.json").read_text())["lc_m"] > 0

        graph.start_command("analysis", ["ros2", "run", "analysis", "analysis_node"])
        graph.start_command("recorder", ["ros2", "run", "bags", "recorder", "--ros-args",
                                         "-p", f"output:={tmp_path / 'bag'}"])
        _wait_for_nodes(graph, {"analysis_node", "recorder"})
        got = _params(graph, ("get", "/analysis_node", "window_frames"),
                      ("set", "/analysis_node", "refresh_period_s", "0.5"),
                      ("set", "/analysis_node", "window_frames", "5"),
                      ("set", "/recorder", "flush_every_s", "0.5"))
        assert "Integer value is: 200" in got[0], got
        assert "Set parameter successful" in got[1], got
        assert "Setting parameter failed: window_frames is read at start-up" in got[2], got
        assert "Set parameter successful" in got[3], got
        for name in ("analysis", "recorder"):
            code, log = _interrupt(graph, name)
            assert code == 0 and "Traceback" not in log, log
    assert (tmp_path / "bag" / "metadata.yaml").is_file()


def test_sim_launch(ros2, tmp_path):
    """sim.launch.py: the contract and /analysis topics, param get/set on its three nodes,
    and Ctrl-C leaves a closed bag."""
    bag = tmp_path / "sim-bag"
    with Graph(tmp_path, env=ros2) as graph:
        graph.start_command("launch", ["ros2", "launch", "filament_lab_bringup", "sim.launch.py",
                                       "preset:=paper", "real_time_factor:=4.0",
                                       f"output:={bag}"])
        wanted = {"/chain", "/tracers", "/arena", "/clock"} | ANALYSIS_TOPICS
        seen = _wait_for(graph, wanted)
        assert wanted <= seen, (wanted - seen, graph.log("launch")[-2000:])
        rate = _hz(graph, "/chain")  # a frame per τ̃ at 4 τ̃ per second
        assert rate is not None and 3 < rate < 5, rate
        arena = json.loads(_echo_once(graph, "/arena", *LATCHED)["data"])
        assert arena["system"] == "sim" and arena["n_tracers"] == 600
        assert _echo_once(graph, "/analysis/mean_cluster_size")["data"] >= 1.0
        got = _params(graph, ("get", "/sim_node", "kappa"),
                      ("get", "/analysis_node", "use_sim_time"), ("get", "/recorder", "output"),
                      ("set", "/sim_node", "kappa", "3.0"),
                      ("set", "/analysis_node", "marker_period_s", "0.5"),
                      ("set", "/recorder", "flush_every_s", "2.0"),
                      ("set", "/sim_node", "use_sim_time", "true"),
                      ("set", "/sim_node", "real_time_factor", "8.0"))
        assert "Double value is: 1.0" in got[0], got
        assert "Boolean value is: True" in got[1], got
        assert f"String value is: {bag}" in got[2], got
        assert "read at start-up" in got[3], got
        assert "this node publishes /clock; it does not follow one" in got[6], got
        assert all("Set parameter successful" in g for g in (*got[4:6], got[7])), got
        faster = _hz(graph, "/chain")
        assert faster is not None and 6.5 < faster < 9.5, faster
        code, log = _interrupt(graph, "launch")
    _assert_clean_launch(code, log, ["recorder", "analysis_node", "sim_node"])
    _assert_closed_bag(bag)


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
    _assert_clean_launch(code, log, ["recorder", "analysis_node", "sim_node"])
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
    assert "sim_node: error: unknown preset 'nonsense'" in log, log[-3000:]
    assert "Traceback" not in log
    for node in ("recorder", "analysis_node"):
        assert re.search(rf"\[{node}-\d+\]: process has finished cleanly", log), log[-3000:]


def test_arena_launch_on_a_video(ros2, tmp_path):
    """arena.launch.py with a video file as ``source``: the tracker's topics and the analysis,
    param get/set on its three nodes, Ctrl-C leaves a closed bag."""
    from render_arena import render

    truth = render(tmp_path / "arena.avi", n_frames=60)
    config = tmp_path / "robot.yaml"
    config.write_text(yaml.safe_dump(truth.config))
    bag = tmp_path / "arena-bag"
    with Graph(tmp_path, env=ros2) as graph:
        graph.start_command("launch", [
            "ros2", "launch", "filament_lab_bringup", "arena.launch.py", "system:=robot",
            f"track_config:={config}", f"source:={tmp_path / 'arena.avi'}", f"output:={bag}"])
        wanted = {"/chain", "/tracers", "/arena", "/tracker/image"} | ANALYSIS_TOPICS
        seen = _wait_for(graph, wanted)
        assert wanted <= seen, (wanted - seen, graph.log("launch")[-2000:])
        rate = _hz(graph, "/tracers")
        assert rate is not None and rate > 5, rate
        arena = json.loads(_echo_once(graph, "/arena", *LATCHED)["data"])
        assert arena["system"] == "robot" and arena["n_tracers"] == len(truth.tracers_px)
        got = _params(graph, ("get", "/tracker_node", "source"),
                      ("set", "/tracker_node", "annotate", "false"),
                      ("get", "/analysis_node", "window_frames"),
                      ("set", "/recorder", "depth", "5"))
        assert got[0].endswith("arena.avi"), got
        assert "Set parameter successful" in got[1], got
        assert "Integer value is: 200" in got[2], got
        assert "read at start-up" in got[3], got
        code, log = _interrupt(graph, "launch")
    _assert_clean_launch(code, log, ["recorder", "analysis_node", "tracker_node"])
    _assert_closed_bag(bag)


def test_replay_launch_on_a_reference_bag(ros2, tmp_path):
    """replay.launch.py on a reference bag, looping and recorded: the replayed and /analysis
    topics, param get/set on replay, analysis and recorder, Ctrl-C leaves a closed bag."""
    bag = tmp_path / "replay-bag"
    with Graph(tmp_path, env=ros2) as graph:
        graph.start_command("launch", [
            "ros2", "launch", "filament_lab_bringup", "replay.launch.py",
            f"bag:={REFERENCE / 'glide'}", "loop:=true", "record:=true", f"output:={bag}"])
        wanted = {"/chain", "/tracers", "/arena", "/clock"} | ANALYSIS_TOPICS
        seen = _wait_for(graph, wanted)
        assert wanted <= seen, (wanted - seen, graph.log("launch")[-2000:])
        before = _hz(graph, "/chain")
        assert before is not None and before > 2, before
        got = _params(graph, ("get", "/replay", "rate"),
                      ("get", "/analysis_node", "reliable"), ("get", "/recorder", "output"),
                      ("set", "/replay", "rate", "-1.0"))
        assert "Double value is: 1.0" in got[0], got
        assert "Boolean value is: True" in got[1], got
        assert f"String value is: {bag}" in got[2], got
        assert "must be positive" in got[3], got
        assert "Set parameter successful" in _param(graph, "set", "/replay", "rate", "3.0")
        after = _hz(graph, "/chain")
        assert after is not None and 2.2 < after / before < 3.8, (before, after)
        code, log = _interrupt(graph, "launch")
    _assert_clean_launch(code, log, ["recorder", "analysis_node", "replay"])
    _assert_closed_bag(bag)
