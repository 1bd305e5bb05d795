"""package.xml files declare what the packages import, with keys the real rosdep resolves.

``rosdep install --from-paths ros_ws/src`` on a Jazzy install installs exactly what the
package.xml files name. rosdep itself (from PyPI) runs here against a local copy of the
rosdistro rules these keys have (tests/data/rosdistro/, copied from ros/rosdistro) and the
project's own ros_ws/rosdep.yaml, in simulation for Ubuntu noble.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from filament_lab_bags import packaging
from support import ROOT

PACKAGES = [ROOT / "bags", ROOT / "analysis", ROOT / "sim_node", ROOT / "tracker_node",
            ROOT / "filament_lab",
            ROOT / "ros_ws" / "src" / "filament_lab_bringup"]
DATA = ROOT / "tests" / "data" / "rosdistro"
ROSDEP = Path(sys.executable).with_name("rosdep")


@pytest.mark.parametrize("package", PACKAGES, ids=lambda p: p.name)
def test_package_xml_declares_every_import(package):
    assert packaging.undeclared(package) == []


def test_a_missing_key_is_found(tmp_path):
    copy = tmp_path / "sim_node"
    shutil.copytree(ROOT / "sim_node", copy, ignore=shutil.ignore_patterns("build", "*.egg-info"))
    xml = copy / "package.xml"
    xml.write_text(xml.read_text().replace("<exec_depend>python3-numba</exec_depend>", ""))
    assert packaging.undeclared(copy) == [
        "numba (imported by filament_lab_sim/engine.py) needs "
        "<exec_depend>python3-numba</exec_depend>"
        " in package.xml"]


def _rosdep(tmp_path: Path, *args: str) -> subprocess.CompletedProcess:
    sources = tmp_path / "sources.list.d"
    sources.mkdir(exist_ok=True)
    (sources / "20-default.list").write_text(
        f"yaml file://{DATA / 'python.yaml'}\nyaml file://{ROOT / 'ros_ws' / 'rosdep.yaml'}\n")
    env = {"PATH": "/usr/bin:/bin", "HOME": str(tmp_path), "ROS_HOME": str(tmp_path / "ros"),
           "ROSDEP_SOURCE_PATH": str(sources),
           "ROSDISTRO_INDEX_URL": f"file://{DATA / 'index-v4.yaml'}"}
    return subprocess.run([str(ROSDEP), *args], env=env, capture_output=True, text=True,
                          timeout=300)


def test_rosdep_resolves_every_key_of_the_workspace(tmp_path):
    update = _rosdep(tmp_path, "update", "--rosdistro", "jazzy")
    assert update.returncode == 0, update.stdout + update.stderr
    proc = _rosdep(tmp_path, "install", "--from-paths", str(ROOT / "ros_ws" / "src"),
                   "--ignore-src", "--simulate", "--reinstall", "--rosdistro", "jazzy",
                   "--os=ubuntu:noble",
                   "-y")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    apt = {w for line in proc.stdout.splitlines() if "apt-get install" in line
           for w in line.split()[line.split().index("install") + 1:] if not w.startswith("-")}
    pip = {line.split()[-1] for line in proc.stdout.splitlines() if "pip" in line
           and "install" in line}
    assert {"ros-jazzy-rclpy", "ros-jazzy-launch-ros", "ros-jazzy-geometry-msgs",
            "python3-numpy", "python3-numba", "python3-opencv", "python3-skimage",
            "python3-yaml"} <= apt, apt
    assert pip == {"rosbags", "mcap", "dask[distributed]", "foxglove-sdk"}, proc.stdout


def test_every_package_is_typed():
    """PEP 561: each installed package ships its py.typed marker, so a lab's mypy reads the
    annotations instead of treating the packages as untyped."""
    import importlib

    for name in ("filament_lab_bags", "filament_lab_analysis", "filament_lab_sim",
                 "filament_lab_tracker", "filament_lab"):
        module = importlib.import_module(name)
        assert (Path(module.__file__).parent / "py.typed").is_file(), name


def test_every_package_names_its_modules_in_all():
    """Each installed package's ``__all__`` is exactly the modules it ships (a module added
    without its name, or a name left behind by a removed module, fails here)."""
    import importlib

    for name in ("filament_lab_bags", "filament_lab_analysis", "filament_lab_sim",
                 "filament_lab_tracker", "filament_lab"):
        module = importlib.import_module(name)
        shipped = {p.stem for p in Path(module.__file__).parent.glob("*.py")} - {"__init__"}
        assert sorted(module.__all__) == sorted(shipped), name
