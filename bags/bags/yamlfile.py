"""Reading a user's YAML file (tracking configuration, sweep, calibration) as one clear error.

A binary file given where YAML is expected (``track V --config arena.mp4``) would otherwise end
in a UnicodeDecodeError traceback.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .errors import FilamentLabError


def load_yaml(path: Path, *, error: type[FilamentLabError], what: str) -> Any:
    """The decoded YAML of ``path``.

    Args:
        path: The file.
        error: The error class to raise (its message is one line).
        what: What the file should be, for the messages ("configuration file", …).

    Raises:
        error: The file is missing, is not text, or is not valid YAML.
    """
    import yaml

    if not path.is_file():
        raise error(f"{path}: no such {what}")
    try:
        return yaml.safe_load(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError:
        raise error(f"{path}: not a text file (a {what} is YAML)") from None
    except yaml.YAMLError as err:
        raise error(f"{path}: not valid YAML ({err.__class__.__name__})") from None
