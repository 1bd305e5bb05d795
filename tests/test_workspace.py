"""ros_ws/ is a colcon workspace of ament_python packages, and .venv/ is an ament prefix."""

import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from support import ROOT

#: ROS package (REP 144 names) → its folder: the design card's folder names, also the
#: names of ros_ws/src's links.
FOLDERS = {"filament_lab_bags": "bags", "filament_lab_analysis": "analysis",
           "filament_lab_sim": "sim_node", "filament_lab_tracker": "tracker_node",
           "filament_lab": "filament_lab", "filament_lab_bringup": "filament_lab_bringup"}
PACKAGES = tuple(FOLDERS)
SOURCES = {name: ROOT / folder for name, folder in FOLDERS.items()}
SOURCES["filament_lab_bringup"] = ROOT / "ros_ws" / "src" / "filament_lab_bringup"
#: The design's executables: `ros2 run PACKAGE EXECUTABLE`.
EXECUTABLES = {"filament_lab_bags": ("recorder", "replay"),
               "filament_lab_analysis": ("analysis_node",), "filament_lab_sim": ("sim_node",),
               "filament_lab_tracker": ("tracker_node",), "filament_lab": ("filament-lab",)}
BIN = Path(sys.executable).parent


def _env():
    return dict(os.environ, PATH=f"{BIN}:{os.environ['PATH']}", PYTHONWARNINGS="ignore")


@pytest.mark.parametrize("name", PACKAGES)
def test_package_xml_is_format_3_ament_python(name):
    from catkin_pkg.package import parse_package

    src = SOURCES[name]
    pkg = parse_package(src / "package.xml")
    assert pkg.package_format == 3 and pkg.name == name
    root = ET.parse(src / "package.xml").getroot()
    # As `ros2 pkg create --build-type ament_python` writes it: the export selects the build;
    # a buildtool_depend on ament_python (no rosdep key) makes `rosdep install` fail.
    assert root.find("export/build_type").text == "ament_python"
    assert root.find("buildtool_depend") is None
    assert (src / "resource" / name).is_file()
    assert "script_dir=$base/lib/" + name in (src / "setup.cfg").read_text()


def test_colcon_sees_ament_python_packages():
    out = subprocess.run([str(BIN / "colcon"), "list"], cwd=ROOT / "ros_ws", env=_env(),
                         capture_output=True, text=True, check=True).stdout
    for name in PACKAGES:
        assert f"{name}\tsrc/{FOLDERS[name]}\t(ros.ament_python)" in out, out


def test_colcon_build(tmp_path):
    proc = subprocess.run(
        [str(BIN / "colcon"), "--log-base", str(tmp_path / "log"), "build",
         "--build-base", str(tmp_path / "build"), "--install-base", str(tmp_path / "install")],
        cwd=ROOT / "ros_ws", env=_env(), capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    for name in PACKAGES:
        prefix = tmp_path / "install" / name
        assert (prefix / "share/ament_index/resource_index/packages" / name).is_file()
        assert (prefix / "share" / name / "package.xml").is_file()
        if name in EXECUTABLES:
            assert list(prefix.glob(f"lib/python3*/site-packages/{name}/__init__.py"))
        # `ros2 run PKG EXE` finds PREFIX/lib/PKG/EXE.
        for exe in EXECUTABLES.get(name, ()):
            assert (prefix / "lib" / name / exe).is_file(), (name, exe)
    # `ros2 launch filament_lab_bringup sim.launch.py` finds PREFIX/share/PKG/launch/FILE.
    share = tmp_path / "install" / "filament_lab_bringup" / "share" / "filament_lab_bringup"
    for launch in ("sim", "arena", "replay"):
        assert (share / "launch" / f"{launch}.launch.py").is_file()
    assert (share / "config" / "sim_paper.yaml").is_file()
    assert (share / "foxglove" / "filament_lab.json").is_file()


def test_venv_is_an_ament_prefix():
    prefix = Path(sys.prefix)
    for name in PACKAGES:
        assert (prefix / "share/ament_index/resource_index/packages" / name).is_file()
    for exe in [e for exes in EXECUTABLES.values() for e in exes]:
        assert (BIN / exe).is_file(), exe
    assert (prefix / "share/filament_lab_bringup/launch/sim.launch.py").is_file()


def test_ci_runs_make_test_and_make_test_runs_pytest():
    """A Makefile edit once dropped the test target and `make test` still exited 0."""
    assert "make test" in (ROOT / ".ci" / "run").read_text()
    dry = subprocess.run(["make", "-n", "test"], cwd=ROOT, capture_output=True, text=True)
    assert dry.returncode == 0 and "-m pytest" in dry.stdout, dry.stdout + dry.stderr
