"""``filament-lab track``: offline tracking of a video file (issue 5)."""

from __future__ import annotations

import argparse

from bags.cli import add_stub


def register_track(subparsers: argparse._SubParsersAction) -> None:
    """``track`` arrives with camera tracking."""
    add_stub(subparsers, "track", help="track a video file into a contract bag (metres, seconds)",
             issue=5, title="camera tracking of robots and worms")
