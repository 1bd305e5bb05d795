"""The real ROS 2 command line for tests, as an arena PC with a Jazzy install has it.

``ros2`` comes from the PATH when a Jazzy install is sourced. Otherwise it is built from the
vendored jazzy sources in ``../shared/ros2-cli/`` (ros2cli, launch, launch_ros and the PyPI
wheels) into a cache folder (``FILAMENT_LAB_ROS2_CLI``, default
``~/.cache/filament-lab/ros2-cli``) that later runs reuse, and the project's requirements are
installed into that venv, as ``rosdep install`` would on a Jazzy install. Then ``ros_ws/`` is
built with that ``colcon`` and its ``install/local_setup.bash`` sourced on top: the nodes run
from the colcon install, not from this test venv.
"""

from __future__ import annotations

import fcntl
import hashlib
import os
import shutil
import subprocess
from pathlib import Path

from support import ROOT

HARNESS = ROOT.parent / "shared" / "ros2-cli"
CACHE = Path(os.environ.get("FILAMENT_LAB_ROS2_CLI",
                            Path.home() / ".cache" / "filament-lab" / "ros2-cli"))


def _sourced(scripts: list[Path], base: dict[str, str]) -> dict[str, str]:
    """The environment after sourcing ``scripts`` in bash, on top of ``base``."""
    line = "set +u; " + "".join(f"source '{s}'; " for s in scripts) + "env -0"
    out = subprocess.run(["bash", "-c", line], env=base, capture_output=True, check=True).stdout
    return dict(item.split("=", 1) for item in out.decode().split("\0") if "=" in item)


def _stamp() -> str:
    digest = hashlib.sha256()
    for path in (HARNESS / "build.sh", ROOT / "requirements.txt"):
        digest.update(path.read_bytes())
    digest.update(str((HARNESS / "ros2cli-jazzy-src.tar.gz").stat().st_size).encode())
    return digest.hexdigest()


def ros2_environment() -> dict[str, str]:
    """An environment whose PATH has ``ros2`` and ``colcon`` (built once, then reused).

    Raises:
        RuntimeError: No Jazzy install is sourced and ../shared/ros2-cli/ is missing, or the
            build failed (its log is named).
    """
    base = {k: v for k, v in os.environ.items() if not k.startswith("PYTEST")}
    if shutil.which("ros2") and os.environ.get("ROS_DISTRO") == "jazzy":
        return base
    if not (HARNESS / "build.sh").is_file():
        raise RuntimeError(f"no ros2 on PATH and no {HARNESS}/build.sh to build one")
    CACHE.mkdir(parents=True, exist_ok=True)
    setup = [CACHE / "venv" / "local_setup.bash", CACHE / "ws" / "install" / "local_setup.bash"]
    with open(CACHE / ".filament-lab.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # one build at a time (pytest-xdist, parallel runs)
        stamp = CACHE / ".filament-lab-stamp"
        if not (stamp.is_file() and stamp.read_text() == _stamp()
                and all(s.is_file() for s in setup)):
            log = CACHE / "filament-lab-build.log"
            with log.open("w") as out:
                steps = [["bash", str(HARNESS / "build.sh"), str(CACHE)],
                         [str(CACHE / "venv" / "bin" / "pip"), "install", "--quiet",
                          "-r", str(ROOT / "requirements.txt")]]
                for step in steps:
                    if subprocess.run(step, stdout=out, stderr=subprocess.STDOUT,
                                      timeout=900).returncode:
                        raise RuntimeError(f"{' '.join(step[:2])} failed; see {log}")
            stamp.write_text(_stamp())
    return _sourced(setup, base)


def colcon_workspace(base: dict[str, str], where: Path) -> dict[str, str]:
    """``colcon build`` of ros_ws/ (build, install and log under ``where``); the environment with
    its install sourced.

    Raises:
        RuntimeError: The build failed (colcon's output is in the message).
    """
    proc = subprocess.run(
        ["colcon", "--log-base", str(where / "log"), "build",
         "--build-base", str(where / "build"), "--install-base", str(where / "install")],
        cwd=ROOT / "ros_ws", env=base, capture_output=True, text=True, timeout=600)
    if proc.returncode:
        raise RuntimeError("colcon build failed:\n" + proc.stdout[-3000:] + proc.stderr[-3000:])
    return _sourced([where / "install" / "local_setup.bash"], base)
