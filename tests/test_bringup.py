"""The bringup package: launch files name real executables and files; every parameter YAML is
accepted by its node; the Foxglove layout plots topics that exist.

These checks read the launch files (fast, in this venv, which has no ``launch``); the real
``ros2 launch`` of each, with its documented arguments, is in tests/test_ros2_cli.py.
"""

import ast
import json
import subprocess
from importlib.metadata import entry_points

import pytest
import yaml
from ros_graph import Graph, executable
from support import ROOT

BRINGUP = ROOT / "ros_ws" / "src" / "filament_lab_bringup"
LAUNCH = sorted((BRINGUP / "launch").glob("*.launch.py"))
CONFIG = BRINGUP / "config"


def _console_scripts() -> dict[str, str]:
    """Console script → the distribution (package) that installs it into lib/PACKAGE/."""
    return {ep.name: ep.dist.name for ep in entry_points(group="console_scripts") if ep.dist}


def _call_kwargs(tree: ast.AST, name: str) -> list[dict[str, ast.AST]]:
    calls = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and getattr(node.func, "id", None) == name:
            calls.append({k.arg: k.value for k in node.keywords})
    return calls


def test_the_three_launch_files_exist():
    assert [p.name for p in LAUNCH] == ["arena.launch.py", "replay.launch.py", "sim.launch.py"]


@pytest.mark.parametrize("path", LAUNCH, ids=lambda p: p.name)
def test_launch_file_names_real_executables_and_files(path):
    tree = ast.parse(path.read_text())
    assert any(isinstance(n, ast.FunctionDef) and n.name == "generate_launch_description"
               for n in tree.body)
    scripts = _console_scripts()
    nodes = _call_kwargs(tree, "Node")
    assert len(nodes) == 3
    for node in nodes:
        package, exe = ast.literal_eval(node["package"]), ast.literal_eval(node["executable"])
        assert scripts.get(exe) == package, (package, exe)
    strings = {n.value for n in ast.walk(tree) if isinstance(n, ast.Constant)
               and isinstance(n.value, str)}
    for name in strings:
        if name.endswith(".yaml") and name != ".yaml":
            assert (CONFIG / name).is_file(), name
        elif name in ("sim_", "track_"):  # [name, LaunchConfiguration(...), ".yaml"]
            assert list(CONFIG.glob(name + "*.yaml")), name
    for arg in _call_kwargs(tree, "DeclareLaunchArgument"):
        assert "description" in arg
    used = {ast.literal_eval(c.args[0]) for c in ast.walk(tree) if isinstance(c, ast.Call)
            and getattr(c.func, "id", None) == "LaunchConfiguration"}
    declared = {ast.literal_eval(c.args[0]) for c in ast.walk(tree) if isinstance(c, ast.Call)
                and getattr(c.func, "id", None) == "DeclareLaunchArgument"}
    assert used <= declared, used - declared


@pytest.mark.parametrize("path", sorted(CONFIG.glob("sim_*.yaml")), ids=lambda p: p.stem)
def test_sim_yaml_is_its_preset_and_runs(tmp_path, path):
    from filament_lab_sim.presets import preset

    params = yaml.safe_load(path.read_text())["sim_node"]["ros__parameters"]
    base = preset(params["preset"])
    assert path.stem == f"sim_{base.preset}"
    for key, value in params.items():
        if key == "topology_args":
            assert json.loads(value) == base.topology_args
        elif hasattr(base, key):
            assert getattr(base, key) == value, key
    with Graph(tmp_path) as graph:
        proc = subprocess.run([executable("sim_node"), "--ros-args", "--params-file", str(path),
                               "-p", "duration:=0.2", "-p", "record_every:=0.1"],
                              env=graph.env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert f"preset {base.preset}: N = {base.n_beads}, N_t = {base.n_tracers}" in proc.stderr
    assert "published 3 frames" in proc.stderr


def _declared(graph: Graph, node_name: str) -> set[str]:
    from rcl_interfaces.srv import ListParameters

    client = graph.listener().create_client(ListParameters, f"/{node_name}/list_parameters")
    assert graph.spin_until(client.service_is_ready, 30)
    future = client.call_async(ListParameters.Request())
    assert graph.spin_until(future.done, 10)
    return set(future.result().result.names)


@pytest.mark.parametrize("node,exe,extra", [
    ("analysis_node", "analysis_node", {}),
    ("recorder", "recorder", {"output": "BAG"}),
])
def test_node_yaml_keys_are_parameters_the_node_declares(tmp_path, node, exe, extra):
    path = CONFIG / ("analysis.yaml" if node == "analysis_node" else "recorder.yaml")
    keys = set(yaml.safe_load(path.read_text())[node]["ros__parameters"])
    extra = {k: (tmp_path / "bag" if v == "BAG" else v) for k, v in extra.items()}
    with Graph(tmp_path) as graph:
        graph.start(node, exe, params_file=path, **extra)
        declared = _declared(graph, node)
        assert graph.stop(node) == 0, graph.log(node)
    assert keys <= declared, keys - declared


def test_tracking_configs_load():
    from filament_lab_tracker.config import load_config

    for system in ("robot", "worm"):
        config = load_config(CONFIG / f"track_{system}.yaml")
        assert config.system == system
    keys = set(yaml.safe_load((CONFIG / "tracker.yaml").read_text())
               ["tracker_node"]["ros__parameters"])
    from filament_lab_tracker.node import PARAMETERS

    assert keys <= {p.name for p in PARAMETERS}, keys - {p.name for p in PARAMETERS}


def test_foxglove_layout_uses_existing_topics():
    from filament_lab_analysis import node as analysis_node
    from filament_lab_analysis.live_view import SCENE_TOPIC

    layout = json.loads((BRINGUP / "foxglove" / "filament_lab.json").read_text())
    published = {analysis_node.PREFIX + n for n in (*analysis_node.PER_FRAME,
                                                    *analysis_node.REFRESHED)}
    published |= {analysis_node.HISTOGRAM, analysis_node.SUMMARY, analysis_node.MARKERS,
                  SCENE_TOPIC, "/chain", "/tracers", "/arena", "/tracker/image"}
    text = json.dumps(layout["configById"])
    topics = {t.split(".")[0] for t in
              __import__("re").findall(r'"(/[a-z_/]+(?:\.[a-z_\[\]:]+)?)"', text)}
    assert topics and topics <= published, topics - published
    panels = set()

    def walk(item):
        if isinstance(item, str):
            panels.add(item)
        else:
            walk(item["first"])
            walk(item["second"])

    walk(layout["layout"])
    assert panels == set(layout["configById"])
