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
