"""Paths and the CLI runner shared by the tests (on pytest's pythonpath)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT / "bags" / "reference"
CLI = Path(sys.executable).with_name("filament-lab")


def run_cli(*args: object, cwd: Path | None = None) -> subprocess.CompletedProcess:
    """Run ``filament-lab`` as a user would; returns the finished process (text output)."""
    env = dict(os.environ, PYTHONWARNINGS="ignore")
    return subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True, cwd=cwd,
                          env=env, timeout=600)
