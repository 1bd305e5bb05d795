"""Errors raised across filament-lab; the CLI turns each into one line on stderr."""

from __future__ import annotations


class FilamentLabError(Exception):
    """Base of every error a user can cause with bad input."""


class ContractError(FilamentLabError):
    """A message, an /arena description or a bag breaks the topic contract."""


class BagError(FilamentLabError):
    """A path is missing, is not a bag, or cannot be read."""


class OutputExistsError(FilamentLabError):
    """An output path exists and ``--force`` was not given."""


def not_a_file(path: object, what: str) -> str:
    """The message for a ``path`` that should be an existing file and is not: a folder given
    where a file is wanted reads differently from a name that does not exist."""
    from pathlib import Path

    try:
        folder = Path(str(path)).is_dir()
    except (OSError, ValueError):
        folder = False
    return f"{path}: a folder, not a {what}" if folder else f"{path}: no such {what}"
