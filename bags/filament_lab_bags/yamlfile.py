"""Reading a user's YAML file (tracking configuration, sweep) as one clear error.

YAML 1.2 (ruamel.yaml's safe loader, which rosbags already brings): ``2e-2`` m and ``1e3`` τ̃
are numbers, as in ROS parameter files, where PyYAML's YAML 1.1 reads them as text; a key
given twice is an error instead of the last value silently winning. A binary file given where
YAML is expected (``track V --config arena.mp4``) would otherwise end in a UnicodeDecodeError
traceback.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

from .errors import FilamentLabError, not_a_file

#: The most values (scalars, lists, mappings, with aliases expanded) a user's file may hold:
#: a configuration has dozens, a sweep hundreds. An alias inside its own anchor (``&a [*a]``)
#: would be endless, and nested aliases grow exponentially.
MAX_VALUES = 100_000


class TooLargeError(ValueError):
    """A decoded file holds more than :data:`MAX_VALUES` values."""


def _count_values(data: Any) -> None:
    stack, seen = [data], 0
    while stack:
        value = stack.pop()
        seen += 1
        if seen > MAX_VALUES:
            raise TooLargeError(f"more than {MAX_VALUES:,} values (an alias inside its own "
                                "anchor, or aliases nested too deep)")
        if isinstance(value, dict):
            stack.extend(value.keys())
            stack.extend(value.values())
        elif isinstance(value, list):
            stack.extend(value)


def parse_yaml(text: str) -> Any:
    """``text`` decoded as YAML 1.2 into plain dicts, lists and scalars.

    Raises:
        ruamel.yaml.YAMLError: Not valid YAML (a key given twice included).
        TooLargeError: More than MAX_VALUES values, or nested past Python's recursion limit.
    """
    from ruamel.yaml import YAML

    try:
        data = YAML(typ="safe").load(text)
    except RecursionError:
        raise TooLargeError("nested too deep") from None
    _count_values(data)
    return data


def load_yaml(path: Path, *, error: type[FilamentLabError], what: str) -> Any:
    """The decoded YAML of ``path``.

    Args:
        path: The file.
        error: The error class to raise (its message is one line).
        what: What the file should be, for the messages ("configuration file", …).

    Raises:
        error: The file is missing, is not text, or is not valid YAML (the message names the
            line and the problem).
    """
    from ruamel.yaml import YAMLError
    from ruamel.yaml.constructor import DuplicateKeyError
    from ruamel.yaml.error import MarkedYAMLError
    from ruamel.yaml.reader import ReaderError

    if not path.is_file():
        raise error(not_a_file(path, what))
    try:
        return parse_yaml(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError:
        raise error(f"{path}: not a text file (a {what} is YAML)") from None
    except TooLargeError as err:
        raise error(f"{path}: not a {what}: {err}") from None
    except DuplicateKeyError as err:  # ruamel's message shows lists and mappings as "[]"
        key = re.search(r'duplicate key "(.*)" with value', str(err.problem))
        where = f", again on line {err.problem_mark.line + 1}" if err.problem_mark else ""
        raise error(f"{path}: not valid YAML (key {key.group(1) if key else '?'!r} is given "
                    f"twice{where})") from None
    except MarkedYAMLError as err:
        mark = err.problem_mark
        where = f"line {mark.line + 1}: " if mark is not None else ""
        problem = " ".join(str(err.problem or err.__class__.__name__).split())
        raise error(f"{path}: not valid YAML ({where}{problem})") from None
    except ReaderError as err:  # a NUL or another control character
        code = err.character if isinstance(err.character, int) else ord(str(err.character)[:1]
                                                                         or "\0")
        raise error(f"{path}: not valid YAML (the control character U+{code:04X} at character "
                    f"{err.position})") from None
    except YAMLError as err:
        raise error(f"{path}: not valid YAML ({err.__class__.__name__})") from None
