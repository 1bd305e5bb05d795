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


class NotWritableError(FilamentLabError):
    """An output's folder cannot be written (a read-only disk, another user's folder)."""


def check_writable(path: object) -> None:
    """Refuse, before any work, an output whose nearest existing folder cannot be written.

    Raises:
        NotWritableError: The folder is read-only or not the user's.
    """
    import os
    from pathlib import Path

    here = Path(str(path)).absolute()
    folder = next((p for p in here.parents if p.exists()), None)
    if folder is not None and not os.access(folder, os.W_OK | os.X_OK):
        raise NotWritableError(f"{path}: cannot write in {folder} (a read-only disk, or a "
                               "folder not yours)")


def not_a_file(path: object, what: str) -> str:
    """The message for a ``path`` that should be an existing file and is not: a folder given
    where a file is wanted reads differently from a name that does not exist."""
    from pathlib import Path

    try:
        folder = Path(str(path)).is_dir()
    except (OSError, ValueError):
        folder = False
    return f"{path}: a folder, not a {what}" if folder else f"{path}: no such {what}"
