"""What counts as a number, in a user's file (YAML, JSON, CSV read as JSON values) and on the
command line.

Python's ``True`` is an ``int``, so ``isinstance(value, int)`` lets ``n_tracers: true`` through
as 1; NaN and infinity are floats that no size or rate can be. A whole number may be written
``600`` or ``6e2`` (which YAML and JSON read as the float 600.0) in every file and option alike;
Python's ``int()`` and ``float()`` also read full-width and other non-ASCII digits, which no
keyboard at an arena types on purpose, so the command line refuses them. Every check of a
value read from a user goes through these.
"""

from __future__ import annotations

import argparse
import math
import re
from pathlib import Path
from typing import Any

#: Floats hold every whole number up to 2⁵³; past it ``6e2``-style input is not exact.
FLOAT_EXACT = 2**53
#: A number as typed: ASCII digits, a sign, a point, an exponent (Python would also read
#: ``1_0`` as 10, full-width digits, and ``nan``/``inf``, which a finite check refuses anyway).
_PLAIN = re.compile(r"[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?|[+-]?(nan|inf|infinity)",
                    re.IGNORECASE)


def whole(value: Any) -> int | None:
    """``value`` as an int when it is a whole number, else None.

    A whole number is an int that is not a bool, or a finite float with no fractional part up
    to 2⁵³ in size (``6e2`` read as 600.0).
    """
    if isinstance(value, bool):
        return None
    if isinstance(value, int):
        return value
    if (isinstance(value, float) and math.isfinite(value) and value.is_integer()
            and abs(value) <= FLOAT_EXACT):
        return int(value)
    return None


def is_whole(value: Any) -> bool:
    """Whether ``value`` is a whole number (see :func:`whole`)."""
    return whole(value) is not None


def is_real(value: Any) -> bool:
    """Whether ``value`` is a finite int or float and not a bool."""
    return (isinstance(value, (int, float)) and not isinstance(value, bool)
            and math.isfinite(value))


def parse_whole(text: str) -> int:
    """A whole number typed by a user: ``600``, ``6e2`` or ``600.0``, in ASCII digits.

    Raises:
        ValueError: Anything else, with a message that quotes ``text``.
    """
    text = text.strip()
    if _PLAIN.fullmatch(text):
        try:
            return int(text)
        except ValueError:
            pass
        try:
            value = whole(float(text))
        except ValueError:
            value = None
        if value is not None:
            return value
        if math.isfinite(float(text)) and float(text).is_integer():
            raise ValueError(f"{text} is too large (past 2^53, where a number written with "
                             "a point or an exponent stops being exact)")
    raise ValueError(f"must be a whole number (such as 600 or 6e2), got {text!r}")


def parse_real(text: str) -> float:
    """A finite number typed by a user, in ASCII digits (``0.5``, ``1e-3``).

    Raises:
        ValueError: Anything else (NaN and infinity too), with a message that quotes ``text``.
    """
    text = text.strip()
    if _PLAIN.fullmatch(text):
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if math.isfinite(value):
            return value
    raise ValueError(f"must be a finite number (such as 0.5 or 1e-3), got {text!r}")


def whole_arg(text: str) -> int:
    """argparse ``type=`` for whole numbers (see :func:`parse_whole`)."""
    try:
        return parse_whole(text)
    except ValueError as err:
        raise argparse.ArgumentTypeError(str(err)) from None


def real_arg(text: str) -> float:
    """argparse ``type=`` for finite numbers (see :func:`parse_real`)."""
    try:
        return parse_real(text)
    except ValueError as err:
        raise argparse.ArgumentTypeError(str(err)) from None


def path_arg(text: str) -> Path:
    """argparse ``type=`` for paths: an empty text is refused (``Path("")`` is the current
    folder, and a message would name it ``.``)."""
    if not text.strip():
        raise argparse.ArgumentTypeError("must name a file or folder, not an empty text")
    return Path(text)


def range_words(minimum: float | None, maximum: float | None, *, positive: bool = False) -> str:
    """A range in the words every check uses: ``positive``, ``non-negative``, ``from 0 to 10``,
    ``at least 1``, ``at most 5`` ("" for none). ``positive`` means above ``minimum`` = 0."""
    if positive:
        return "positive" + (f" and at most {maximum:g}" if maximum is not None else "")
    if minimum is not None and maximum is not None:
        return f"from {minimum:g} to {maximum:g}"
    if minimum == 0:
        return "non-negative"
    if minimum is not None:
        return f"at least {minimum:g}"
    return f"at most {maximum:g}" if maximum is not None else ""


def in_range(value: float, minimum: float | None, maximum: float | None, *,
             positive: bool = False) -> bool:
    """Whether ``value`` lies in the range :func:`range_words` says."""
    return not ((positive and not value > 0) or (minimum is not None and value < minimum)
                or (maximum is not None and value > maximum))
