"""What every node shares (filament_lab_bags.rosnode): a parameter it does not declare is one line
naming the
nearest declared one, never a silent default."""

import os
import signal
import subprocess
import time
from pathlib import Path

import pytest
import yaml
from render_arena import render
from ros_graph import Graph, executable
from support import REFERENCE, assert_one_line_error

pytest.importorskip("rclpy")


@pytest.mark.parametrize("exe,needed,typo,nearest", [
    ("sim_node", {}, "kapa", "kappa"),
    ("analysis_node", {}, "window_frame", "window_frames"),
    ("recorder", {"output": "BAG"}, "flush_every", "flush_every_s"),
    ("replay", {"bag": str(REFERENCE / "glide")}, "rat", "rate"),
    ("tracker_node", {"config": "CONFIG", "source": "VIDEO"}, "fsp", "fps"),
])
def test_an_undeclared_parameter_is_refused(tmp_path, exe, needed, typo, nearest):
    if exe == "tracker_node":
        truth = render(tmp_path / "v.avi", n_frames=2)
        (tmp_path / "c.yaml").write_text(yaml.safe_dump(truth.config))
    where = {"BAG": tmp_path / "bag", "CONFIG": tmp_path / "c.yaml", "VIDEO": tmp_path / "v.avi"}
    args = [executable(exe), "--ros-args", "-p", f"{typo}:=3"]
    for key, value in needed.items():
        args += ["-p", f"{key}:={where.get(value, value)}"]
    with Graph(tmp_path) as graph:
        proc = subprocess.run(args, env=graph.env, capture_output=True, text=True, timeout=120)
    assert_one_line_error(proc, f"{exe} has no parameter '{typo}'; did you mean '{nearest}'?")
    assert not (tmp_path / "bag").exists()  # refused before the recorder creates its bag


@pytest.mark.parametrize("exe,args,words", [
    ("sim_node", ["n_beads:=2.5"], "parameter n_beads must be a whole number, got 2.5"),
    ("sim_node", ["n_tracers:=true"], "parameter n_tracers must be a whole number, got True"),
    ("sim_node", ["seed:=-1"], "parameter seed must be from 0 to 9.22337e+18, got -1"),
    ("sim_node", ["real_time_factor:=inf"], "parameter real_time_factor must be a finite number"),
    ("analysis_node", ["link_factor:=-1.0"], "parameter link_factor must be positive"),
    ("analysis_node", ["link_factor:=1e6"],
     "parameter link_factor must be positive and at most 10, got 1000000.0"),
    ("analysis_node", ["queue_depth:=0"], "parameter queue_depth must be at least 1, got 0"),
    ("analysis_node", ["foxglove_port:=70000"],
     "parameter foxglove_port must be from 0 to 65535, got 70000"),
    ("analysis_node", ["marker_period_s:=-1.0"],
     "parameter marker_period_s must be non-negative, got -1.0"),
    ("analysis_node", ["master_curve:=BAG/curve.json"],
     "parameter master_curve: BAG/curve.json: cannot be read"),
    ("recorder", ["output:=BAG", "flush_every_s:=0.0"],
     "parameter flush_every_s must be positive, got 0.0"),
    ("recorder", ["output:=BAG", "depth:=-1"], "parameter depth must be at least 1, got -1"),
    ("replay", [f"bag:={REFERENCE / 'glide'}", "wait_for_subscribers:=-1"],
     "parameter wait_for_subscribers must be non-negative, got -1"),
    # rclpy refuses it (InvalidParameterTypeException: … expecting type 'BOOL': loop).
    ("replay", [f"bag:={REFERENCE / 'glide'}", "loop:=2"],
     "replay: error: parameter loop must be true or false, got 2"),
])
def test_a_bad_value_is_refused_at_start(tmp_path, exe, args, words):
    argv = [executable(exe), "--ros-args"]
    for arg in args:
        argv += ["-p", arg.replace("BAG", str(tmp_path / "bag"))]
    with Graph(tmp_path) as graph:
        proc = subprocess.run(argv, env=graph.env, capture_output=True, text=True, timeout=120)
    assert_one_line_error(proc, words.replace("BAG", str(tmp_path / "bag")))
    assert not (tmp_path / "bag").exists()


def _catches_sigterm(pid: int) -> bool:
    """Whether the process has a SIGTERM handler: Python installs none, filament_lab_bags.nodestart
    does."""
    status = Path(f"/proc/{pid}/status").read_text()
    caught = int(next(line.split()[1] for line in status.splitlines()
                      if line.startswith("SigCgt:")), 16)
    return bool(caught >> (signal.SIGTERM - 1) & 1)


@pytest.mark.parametrize("after_s", [0.0, 0.05, 0.3, 0.7])
def test_ctrl_c_while_a_node_is_still_importing_is_a_clean_exit(tmp_path, after_s):
    """The handlers are installed before numpy, numba and rclpy load (filament_lab_bags.nodestart).

    The delay counts from the handlers' installation: before it, the interpreter is still in
    ``site``, where a Ctrl-C is fatal to any Python program (CPython's init_import_site).
    """
    with Graph(tmp_path) as graph:
        # The graph's own process: killed by it if an assertion fails first.
        proc = graph.start_command("analysis", [executable("analysis_node")])
        deadline = time.monotonic() + 30
        while not _catches_sigterm(proc.pid):
            assert proc.poll() is None and time.monotonic() < deadline
            time.sleep(0.001)
        # Read after the handler was seen, so numpy was not loaded when it was installed.
        assert "_multiarray_umath" not in Path(f"/proc/{proc.pid}/maps").read_text()
        time.sleep(after_s)
        os.killpg(proc.pid, signal.SIGINT)
        os.killpg(proc.pid, signal.SIGINT)  # the terminal's and launch's
        code = proc.wait(timeout=60)
    out = graph.log("analysis")
    assert code == 0 and "Traceback" not in out, out
