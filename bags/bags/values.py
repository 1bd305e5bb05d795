"""What counts as a number in a user's file (YAML, JSON, CSV read as JSON values).

Python's ``True`` is an ``int``, so ``isinstance(value, int)`` lets ``n_tracers: true`` through
as 1; NaN and infinity are floats that no size or rate can be. Every check of a value read
from a user's file goes through these two.
"""

from __future__ import annotations

import math
from typing import Any


def is_whole(value: Any) -> bool:
    """Whether ``value`` is a Python int and not a bool (``6e2`` read as 600.0 is not)."""
    return isinstance(value, int) and not isinstance(value, bool)


def is_real(value: Any) -> bool:
    """Whether ``value`` is a finite int or float and not a bool."""
    return (isinstance(value, (int, float)) and not isinstance(value, bool)
            and math.isfinite(value))
