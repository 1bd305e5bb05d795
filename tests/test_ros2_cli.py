"""The stack through the real ROS 2 command line: colcon, ros2 run, ros2 launch, topic, param.

Everything runs as on an arena PC (tests/ros2_cli.py): ``colcon build`` and ``colcon test`` of
ros_ws/, ``ros2 pkg executables``, ``ros2 run`` of every executable, and each launch file with
its documented arguments, while ``ros2 topic list/hz/echo`` and ``ros2 param get/set`` look at
the running graph. Ctrl-C is a SIGINT to the launch's process group, as a terminal sends it.
"""

from __future__ import annotations

import json
import re
import subprocess
from pathlib import Path

from ros2_cli_steps import (
    EXECUTABLES,
    in_graph,
    interrupt,
    ros2_params,
    wait_for_nodes,
)
from ros_graph import Graph
from support import REFERENCE, ROOT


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


def _assert_described(out: str, table) -> None:
    """``ros2 param describe``'s blocks each give the row's description with its unit, its
    range (min and max where it has one) and read-only for what is read at start-up."""
    blocks = {b.splitlines()[0].strip(): b for b in out.split("Parameter name: ")[1:]}
    assert set(blocks) == {p.name for p in table}, out
    for p in table:
        block = blocks[p.name]
        unit = f" [{p.unit}]" if p.unit else ""
        assert f"  Description: {p.description}{unit}" in block, block
        assert ("Read only: true" in block) is (not p.live), block
        ranged = p.kind in ("int", "float") and (p.positive or p.minimum is not None
                                                 or p.maximum is not None)
        assert ("Min value:" in block and "Max value:" in block) is ranged, block
        assert f"Additional constraints: {p.rule()}" in block, block


def test_ros2_run_of_every_executable(ros2, tmp_path):
    """`ros2 run` of each executable (tracker_node on a video in the arena launch below); the
    long-running ones answer `ros2 param` and stop on Ctrl-C with exit status 0."""
    with Graph(tmp_path, env=ros2) as graph:
        sim = in_graph(graph, "ros2", "run", "filament_lab_sim", "sim_node", "--ros-args",
                   "-p", "duration:=0.5", "-p", "record_every:=0.1", timeout=120)
        assert sim.returncode == 0 and "published 6 frames" in sim.stderr, sim.stderr
        typo = in_graph(graph, "ros2", "run", "filament_lab_sim", "sim_node", "--ros-args",
                    "-p", "kapa:=3.0", timeout=120)
        assert typo.returncode == 2, typo.stderr
        assert typo.stderr.strip().splitlines()[-1] == (
            "sim_node: error: sim_node has no parameter 'kapa'; did you mean 'kappa'?")
        replay = in_graph(graph, "ros2", "run", "filament_lab_bags", "replay", "--ros-args",
                      "-p", f"bag:={REFERENCE / 'glide'}", "-p", "rate:=50.0", timeout=120)
        assert replay.returncode == 0 and "replay: published" in replay.stderr, replay.stderr
        tracker = in_graph(graph, "ros2", "run", "filament_lab_tracker", "tracker_node",
                           timeout=120)
        assert tracker.returncode == 2 and tracker.stderr.strip().splitlines() == [
            "tracker_node: error: parameter config is required: The tracking YAML (the keys of "
            "filament-lab track)."], tracker.stderr
        cli = in_graph(graph, "ros2", "run", "filament_lab", "filament-lab", "reprocess",
                   str(REFERENCE / "glide"), "--out", str(tmp_path / "report"), timeout=300)
        assert cli.returncode == 0, cli.stderr
        assert json.loads((tmp_path / "report" / "summary.json").read_text())["lc_m"] > 0

        graph.start_command("analysis", ["ros2", "run", "filament_lab_analysis", "analysis_node"])
        graph.start_command("recorder", ["ros2", "run", "filament_lab_bags", "recorder",
                                         "--ros-args", "-p", f"output:={tmp_path / 'bag'}"])
        wait_for_nodes(graph, {"analysis_node", "recorder"})
        got = ros2_params(graph, ("get", "/analysis_node", "window_frames"),
                      ("set", "/analysis_node", "refresh_period_s", "0.5"),
                      ("set", "/analysis_node", "window_frames", "5"),
                      ("set", "/recorder", "flush_every_s", "0.5"))
        assert "Integer value is: 200" in got[0], got
        assert "Set parameter successful" in got[1], got
        assert "Setting parameter failed: window_frames is read at start-up" in got[2], got
        assert "Set parameter successful" in got[3], got
        # Every parameter's description, unit, range and read-only, through `ros2 param
        # describe`; a bad value set live gets the words a bad start value gets.
        from filament_lab_analysis.node import PARAMETERS as ANALYSIS
        from filament_lab_bags.recorder import PARAMETERS as RECORDER

        got = ros2_params(graph, ("describe", "/analysis_node", *(p.name for p in ANALYSIS)),
                          ("describe", "/recorder", *(p.name for p in RECORDER)),
                          ("set", "/analysis_node", "refresh_period_s", "-1.0"),
                          ("set", "/analysis_node", "marker_period_s", "0"))
        _assert_described(got[0], ANALYSIS)
        _assert_described(got[1], RECORDER)
        assert got[2].endswith("Setting parameter failed: parameter refresh_period_s must be "
                               "positive, got -1.0"), got[2]
        assert "Set parameter successful" in got[3], got  # an int for a float is taken
        for name in ("analysis", "recorder"):
            code, log = interrupt(graph, name)
            assert code == 0 and "Traceback" not in log, log
    assert (tmp_path / "bag" / "metadata.yaml").is_file()


