"""The nodes' console scripts (``ros2 run``): SIGINT and SIGTERM are caught before the imports.

A node spends about a second importing numpy, numba and rclpy. A Ctrl-C in that second used to
end in a KeyboardInterrupt traceback from whichever module was loading (and ``ros2 launch``
reported "process has died"). Here the handlers are installed first, with nothing but the
standard library loaded; they only set a flag, which :func:`filament_lab_bags.rosnode.run` reads,
and a
node stopped while still importing exits 0 without starting.
"""

from __future__ import annotations

import importlib
import signal


class StopFlag:
    """SIGINT and SIGTERM set :attr:`requested` instead of raising wherever the main thread is;
    after :meth:`ignore_further` both are ignored, so a second Ctrl-C (``ros2 launch`` forwards
    one on top of the terminal's) cannot cut a shutdown short."""

    def __init__(self) -> None:
        self.requested = False
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, self._handle)

    def _handle(self, signum: int, frame: object) -> None:
        self.requested = True

    def ignore_further(self) -> None:
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, signal.SIG_IGN)


_FLAG: StopFlag | None = None


def stop_flag() -> StopFlag:
    """The process's one flag (its handlers installed on the first call)."""
    global _FLAG
    if _FLAG is None:
        _FLAG = StopFlag()
    return _FLAG


def _start(module: str) -> int:
    flag = stop_flag()
    main = importlib.import_module(module).main
    return 0 if flag.requested else int(main())


def sim_node() -> int:
    """``ros2 run filament_lab_sim sim_node``."""
    return _start("filament_lab_sim.node")


def analysis_node() -> int:
    """``ros2 run filament_lab_analysis analysis_node``."""
    return _start("filament_lab_analysis.node")


def tracker_node() -> int:
    """``ros2 run filament_lab_tracker tracker_node``."""
    return _start("filament_lab_tracker.node")


def recorder() -> int:
    """``ros2 run filament_lab_bags recorder``."""
    return _start("filament_lab_bags.recorder")


def replay() -> int:
    """``ros2 run filament_lab_bags replay``."""
    return _start("filament_lab_bags.replay")
