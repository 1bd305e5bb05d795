"""What a package's modules import against what its ``package.xml`` declares.

On a Jazzy install ``rosdep install --from-paths ros_ws/src`` installs exactly what the
``package.xml`` files name, so an import that no key covers works in the developer's venv and
fails at the arena. Each package's own ``test/`` (run by ``colcon test``) and the project's
suite check both directions with this module: every third-party import has its rosdep key
declared, and every module imports in the environment at hand.

Keys are rosdistro's (``rosdep/python.yaml``) where rosdistro has one; the pip-only keys it
lacks (mcap, dask, foxglove-sdk) are defined in ``ros_ws/rosdep.yaml``.
"""

from __future__ import annotations

import ast
import importlib
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

#: Top-level import name → the rosdep key that installs it.
IMPORT_KEYS = {
    "numpy": "python3-numpy",
    "scipy": "python3-scipy",
    "matplotlib": "python3-matplotlib",
    "yaml": "python3-yaml",
    "ruamel": "python3-ruamel.yaml",
    "cv2": "python3-opencv",
    "numba": "python3-numba",
    "skimage": "python3-skimage",
    "tqdm": "python3-tqdm",
    "rosbags": "python3-rosbags-pip",
    "mcap": "python3-mcap-pip",
    "dask": "python3-dask-distributed-pip",
    "distributed": "python3-dask-distributed-pip",
    "foxglove": "python3-foxglove-sdk-pip",
    "catkin_pkg": "python3-catkin-pkg",
    "launch": "launch",
    "launch_ros": "launch_ros",
    "rclpy": "rclpy",
    "rcl_interfaces": "rcl_interfaces",
    "std_msgs": "std_msgs",
    "geometry_msgs": "geometry_msgs",
    "sensor_msgs": "sensor_msgs",
    "visualization_msgs": "visualization_msgs",
    "rosgraph_msgs": "rosgraph_msgs",
    "filament_lab_bags": "filament_lab_bags",
    "filament_lab_analysis": "filament_lab_analysis",
    "filament_lab_sim": "filament_lab_sim",
    "filament_lab_tracker": "filament_lab_tracker",
}
#: Dependency tags that make a key available when the package runs.
_RUN_TAGS = ("depend", "exec_depend")


def _sources(package: Path) -> list[Path]:
    """The package's Python modules and launch files (not its tests or build output)."""
    skip = {"test", "build", "install", "log"}
    return sorted(p for p in package.rglob("*.py")
                  if not skip & set(p.relative_to(package).parts[:-1])
                  and p.name != "setup.py")


def module_of(package: Path) -> str:
    """The Python package a ROS package's folder holds: its ``package.xml`` name (the folders
    keep the design card's names; the packages and modules carry the project's prefix)."""
    import xml.etree.ElementTree as ET

    return ET.parse(package / "package.xml").getroot().findtext("name") or package.name


def imports(package: Path) -> dict[str, list[str]]:
    """Third-party top-level imports of ``package`` (its folder): name → files that import it.

    Function-level imports count too; relative imports, the standard library and the package
    itself do not.
    """
    found: dict[str, list[str]] = {}
    own = module_of(package)
    for path in _sources(package):
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and not node.level and node.module:
                names = [node.module]
            else:
                continue
            for name in names:
                top = name.split(".")[0]
                if top in sys.stdlib_module_names or top in ("__future__", own):
                    continue
                found.setdefault(top, []).append(str(path.relative_to(package)))
    return found


def declared(package: Path) -> set[str]:
    """The rosdep keys ``package.xml`` makes available at run time."""
    root = ET.parse(package / "package.xml").getroot()
    return {e.text.strip() for tag in _RUN_TAGS for e in root.iter(tag) if e.text}


def undeclared(package: Path) -> list[str]:
    """One line per import whose rosdep key ``package.xml`` does not declare (empty: all are)."""
    keys = declared(package)
    problems = []
    for name, files in sorted(imports(package).items()):
        key = IMPORT_KEYS.get(name)
        if key is None:
            problems.append(f"{name} (imported by {files[0]}) has no known rosdep key")
        elif key not in keys:
            problems.append(f"{name} (imported by {files[0]}) needs <exec_depend>{key}"
                            "</exec_depend> in package.xml")
    return problems


def unimportable(package: Path) -> list[str]:
    """One line per module of ``package`` that fails to import here (empty: all import)."""
    problems = []
    own = module_of(package)
    for path in _sources(package):
        parts = path.relative_to(package).with_suffix("").parts
        if parts[0] != own:
            continue  # launch files and the like are not modules of the package
        module = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        try:
            importlib.import_module(module)
        except Exception as err:  # noqa: BLE001 - every failure is a finding
            problems.append(f"{module}: {type(err).__name__}: {err}")
    return problems
