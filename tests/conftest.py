"""Fixtures over tests/support.py."""

import pytest
from support import REFERENCE, run_cli


@pytest.fixture(scope="session")
def reference():
    return REFERENCE


@pytest.fixture
def cli():
    return run_cli
