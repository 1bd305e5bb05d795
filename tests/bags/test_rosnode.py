"""What every node shares (bags.rosnode): a parameter it does not declare is one line naming the
nearest declared one, never a silent default."""

import subprocess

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
