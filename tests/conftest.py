"""Fixtures over tests/support.py."""

from pathlib import Path

import pytest
from support import REFERENCE, run_cli, run_cli_here


@pytest.fixture(scope="session")
def reference():
    return REFERENCE


@pytest.fixture
def cli():
    return run_cli


@pytest.fixture
def cli_here():
    """``filament-lab`` in the test's own process, for bad-input cases (support.run_cli_here)."""
    return run_cli_here


@pytest.fixture(scope="module")
def ros2(tmp_path_factory) -> dict[str, str]:
    """The environment with ros2 and the colcon install of ros_ws/ sourced."""
    from ros2_cli import colcon_workspace, ros2_environment

    return colcon_workspace(ros2_environment(), tmp_path_factory.mktemp("ros_ws"))


#: The slowest test files, slowest first (``pytest -n 3 --dist loadfile --durations=0`` on two
#: cores, summed per file). xdist hands out whole files in collection order, so starting with the
#: longest ones leaves no single long file for the end: 444 s → 415 s in a simulation of that
#: run's durations. Only the order changes; a file missing from the list runs after these.
#: test_bad_files.py (about 3 min in a loaded run of 2026-12-16: the outside reads' cases) was
#: missing, and ran last.
SLOWEST_FIRST = (
    "test_ros2_launch.py", "tracker_node/test_cameras.py", "test_bad_files.py",
    "sim_node/test_engine.py",
    "bags/test_foreign_bags.py", "filament_lab/test_sweep.py", "test_ros2_cli.py",
    "analysis/test_node.py", "bags/test_replay.py", "filament_lab/test_sweep_survives.py",
    "tracker_node/test_track.py", "filament_lab/test_compare.py", "bags/test_recorder.py",
    "tracker_node/test_preview.py", "tracker_node/test_node.py",
    "filament_lab/test_calibration.py", "analysis/test_reprocess_cli.py",
    "tracker_node/test_calibrate.py", "bags/test_rosnode.py", "sim_node/test_sim_cli.py",
    "test_bringup.py",
)


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    tests = Path(__file__).parent
    rank = {name: i for i, name in enumerate(SLOWEST_FIRST)}

    def key(item: pytest.Item) -> int:
        path = Path(str(item.fspath))
        name = path.relative_to(tests).as_posix() if path.is_relative_to(tests) else ""
        return rank.get(name, len(rank))

    items.sort(key=key)  # stable: tests keep their order within a file
