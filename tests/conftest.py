"""Fixtures over tests/support.py."""

import pytest
from support import REFERENCE, run_cli


@pytest.fixture(scope="session")
def reference():
    return REFERENCE


@pytest.fixture
def cli():
    return run_cli


@pytest.fixture(scope="module")
def ros2(tmp_path_factory) -> dict[str, str]:
    """The environment with ros2 and the colcon install of ros_ws/ sourced."""
    from ros2_cli import colcon_workspace, ros2_environment

    return colcon_workspace(ros2_environment(), tmp_path_factory.mktemp("ros_ws"))
