"""Frames: one instant of tracers and beads as arrays, and their assembly from two topics.

/chain and /tracers arrive as separate messages (in a bag or live, in either order); analysis
wants them together. :class:`FrameAssembler` pairs them by header stamp and is shared by the
offline reader and the online node, so both see the same frames.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Frame:
    """Positions at one instant, frame ``arena``, metres.

    Attributes:
        stamp_ns: Header stamp (ns).
        tracers: Tracer centres, shape (N_t, 2), m.
        beads: Filament bead centres, head first, shape (N, 2), m.
    """

    stamp_ns: int
    tracers: np.ndarray
    beads: np.ndarray


class FrameAssembler:
    """Pair /chain and /tracers messages of equal stamp into :class:`Frame` objects.

    A stamp whose partner never comes (a dropped message) is completed with the latest known
    other half once ``max_pending`` newer stamps are waiting, or at :meth:`finish`; a stamp for
    which no other half was ever seen is dropped.

    Args:
        max_pending: Incomplete stamps held before the oldest is completed.
    """

    def __init__(self, *, max_pending: int = 8) -> None:
        self.max_pending = max_pending
        self._pending: dict[int, list[np.ndarray | None]] = {}
        self._last: list[np.ndarray | None] = [None, None]
        self.completed_with_stale = 0

    def push_chain(self, stamp_ns: int, beads: np.ndarray) -> Iterator[Frame]:
        """Add a /chain message; yield the frames it completes, oldest first."""
        return self._push(stamp_ns, 1, beads)

    def push_tracers(self, stamp_ns: int, tracers: np.ndarray) -> Iterator[Frame]:
        """Add a /tracers message; yield the frames it completes, oldest first."""
        return self._push(stamp_ns, 0, tracers)

    def finish(self) -> Iterator[Frame]:
        """Yield every frame still pending, completed with the latest other half."""
        for stamp in sorted(self._pending):
            frame = self._complete(stamp, stale=True)
            if frame is not None:
                yield frame

    def _push(self, stamp_ns: int, slot: int, array: np.ndarray) -> Iterator[Frame]:
        entry = self._pending.setdefault(stamp_ns, [None, None])
        entry[slot] = array
        if entry[0] is not None and entry[1] is not None:
            for older in sorted(s for s in self._pending if s < stamp_ns):
                frame = self._complete(older, stale=True)
                if frame is not None:
                    yield frame
            frame = self._complete(stamp_ns, stale=False)
            if frame is not None:
                yield frame
        elif len(self._pending) > self.max_pending:
            frame = self._complete(min(self._pending), stale=True)
            if frame is not None:
                yield frame

    def _complete(self, stamp_ns: int, *, stale: bool) -> Frame | None:
        entry = self._pending.pop(stamp_ns)
        for slot in (0, 1):
            if entry[slot] is None:
                entry[slot] = self._last[slot]
            else:
                self._last[slot] = entry[slot]
        if entry[0] is None or entry[1] is None:
            return None
        if stale:
            self.completed_with_stale += 1
        return Frame(stamp_ns=stamp_ns, tracers=entry[0], beads=entry[1])
