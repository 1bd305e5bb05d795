"""Node parameters declared once: one table per node, one check, one message format.

Each node lists its parameters as :class:`Param` rows (name, default, unit, range,
description, whether it may change while the node runs). The same row

- checks the start value (``-p``, ``--params-file``) and every ``ros2 param set``, with one
  message: ``parameter NAME must be RULE, got VALUE``;
- gives the ``ParameterDescriptor`` that ``ros2 param describe`` shows (description with the
  unit, range, read-only for what is read at start-up only);
- makes the node's page of the documentation (``docs/gen_reference.py``).

Imports no ROS: the descriptor's message class is imported when a node asks for it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from .values import in_range, is_real, range_words, whole

__all__ = ["STRING_ARRAY", "Param", "markdown_table"]

#: The default of a string-array parameter that has none (``topics``: every topic).
STRING_ARRAY = ()


@dataclass(frozen=True, kw_only=True)
class Param:
    """One node parameter.

    Attributes:
        name: The ROS parameter name.
        default: Its value when not given; its type is the parameter's (bool, int, float, str,
            or ``STRING_ARRAY`` for a list of texts). An int given for a float is taken.
        description: What it does, in a sentence or two (the unit goes in ``unit``).
        unit: The unit of a number (``s``, ``τ̃``, ``σ``, ``frames``), or "".
        minimum: Smallest value allowed (inclusive), or None.
        positive: The value must be above 0 (with ``minimum`` None).
        maximum: Largest value allowed (inclusive), or None.
        choices: The texts allowed, or () for any.
        required: A text that must not be empty.
        live: ``ros2 param set`` changes it while the node runs; otherwise it is read at
            start-up and shown read-only.
    """

    name: str
    default: Any
    description: str
    unit: str = ""
    minimum: float | None = None
    positive: bool = False
    maximum: float | None = None
    choices: tuple[str, ...] = ()
    required: bool = False
    live: bool = False

    @property
    def kind(self) -> str:
        """``bool``, ``int``, ``float``, ``str`` or ``str[]``."""
        if self.default is STRING_ARRAY:
            return "str[]"
        return type(self.default).__name__

    def type_rule(self) -> str:
        """The parameter's type in words (``a whole number``)."""
        return {"bool": "true or false", "int": "a whole number", "float": "a finite number",
                "str": "text", "str[]": "a list of texts"}[self.kind]

    def range_rule(self) -> str:
        """The values allowed besides the type, in words (``positive``, ``from 0 to 65535``,
        ``one of a, b``), or ""."""
        if self.choices:
            return "one of " + ", ".join(self.choices)
        words = range_words(self.minimum, self.maximum, positive=self.positive)
        return words or ("not empty" if self.required else "")

    def rule(self) -> str:
        """Type and range in words (``a whole number, at least 1``)."""
        return ", ".join(filter(None, (self.type_rule(), self.range_rule())))

    def check(self, value: Any) -> Any:
        """``value`` as the parameter's type, within its range.

        Raises:
            ValueError: ``parameter NAME must be RULE, got VALUE`` (``is required: WHAT`` for
                a required text left empty).
        """
        kind = self.kind
        converted = self._typed(value)
        if converted is None:
            raise ValueError(f"parameter {self.name} must be {self.type_rule()}, got {value!r}")
        if kind == "str" and self.required and not converted:
            raise ValueError(f"parameter {self.name} is required: {self.description}")
        if self.choices:
            allowed = converted in self.choices
        else:
            allowed = kind not in ("int", "float") or in_range(
                converted, self.minimum, self.maximum, positive=self.positive)
        if not allowed:
            raise ValueError(f"parameter {self.name} must be {self.range_rule()}, got {value!r}")
        return converted

    def _typed(self, value: Any) -> Any:
        """``value`` as the parameter's type, or None."""
        kind = self.kind
        if kind == "bool":
            return value if isinstance(value, bool) else None
        if kind == "str[]":
            if value is None:
                return []
            if isinstance(value, (str, bytes)) or not isinstance(value, Sequence):
                return None
            return [str(v) for v in value]
        if kind == "str":  # `-p source:=0` arrives as an integer
            ok = isinstance(value, str) or (isinstance(value, int) and not isinstance(value, bool))
            return str(value) if ok else None
        if kind == "int":
            return whole(value)
        return float(value) if is_real(value) else None

    def descriptor(self) -> Any:
        """The ``rcl_interfaces/ParameterDescriptor`` for ``declare_parameter``."""
        from rcl_interfaces.msg import (
            FloatingPointRange,
            IntegerRange,
            ParameterDescriptor,
            ParameterType,
        )

        types = {"bool": ParameterType.PARAMETER_BOOL, "int": ParameterType.PARAMETER_INTEGER,
                 "float": ParameterType.PARAMETER_DOUBLE, "str": ParameterType.PARAMETER_STRING,
                 "str[]": ParameterType.PARAMETER_STRING_ARRAY}
        unit = f" [{self.unit}]" if self.unit else ""
        descriptor = ParameterDescriptor(
            name=self.name, type=types[self.kind], description=self.description + unit,
            additional_constraints=f"{self.rule()}; "
                                   + ("may change while running" if self.live
                                      else "read at start-up"),
            read_only=not self.live,
            # An int given for a float, `-p source:=0` for a text: check() converts, once.
            dynamic_typing=self.kind in ("float", "str"))
        low = 0.0 if self.positive else self.minimum
        if self.kind == "float" and (low is not None or self.maximum is not None):
            descriptor.floating_point_range = [FloatingPointRange(
                from_value=float(-math.inf if low is None else low),
                to_value=float(math.inf if self.maximum is None else self.maximum), step=0.0)]
        elif self.kind == "int" and (low is not None or self.maximum is not None):
            descriptor.integer_range = [IntegerRange(
                from_value=int(low + 1 if self.positive else low) if low is not None else -2**63,
                to_value=int(self.maximum) if self.maximum is not None else 2**63 - 1, step=1)]
        return descriptor

    def ros_default(self) -> Any:
        """The default as ``declare_parameter`` takes it (a type for a list with none)."""
        if self.kind == "str[]":
            from rclpy.parameter import Parameter

            return Parameter.Type.STRING_ARRAY
        return self.default


def markdown_table(params: Sequence[Param]) -> str:
    """The node reference's table: name, type, default, unit, allowed, live, description."""
    rows = ["| parameter | type | default | unit | allowed | changes while running | "
            "description |", "|---|---|---|---|---|---|---|"]
    for p in params:
        default = "—" if p.kind == "str[]" else (
            str(p.default).lower() if isinstance(p.default, bool) else f"`{p.default!r}`"
            if isinstance(p.default, str) else f"`{p.default:g}`")
        rows.append(f"| `{p.name}` | {p.kind} | {default} | {p.unit or '—'} | {p.rule()} | "
                    f"{'yes' if p.live else 'no'} | {p.description} |")
    return "\n".join(rows)
