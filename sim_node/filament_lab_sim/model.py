"""Simulation parameters, their units, and the ``--set`` keys of ``filament-lab sim``.

Lengths are in σ (bead diameter), times in τ̃ = σ²γ/kT, energies in kT; ``length_unit_m`` and
``time_unit_s`` convert to the SI units of the bags.
"""

from __future__ import annotations

import dataclasses
import difflib
import json
import math
from dataclasses import dataclass, field
from typing import Any

from filament_lab_bags.errors import FilamentLabError
from filament_lab_bags.values import (
    in_range,
    is_real,
    is_whole,
    parse_real,
    parse_whole,
    range_words,
    whole,
)

TOPOLOGIES = ("linear", "split_tail", "starfish", "snake", "scoop")


class ParameterError(FilamentLabError):
    """A simulation parameter is unknown or out of range."""


@dataclass
class SimParams:
    """Every parameter of a Brownian-dynamics run (σ, τ̃, kT units unless the name says).

    Attributes:
        n_beads: Beads N of the filament (of the backbone for branched ones).
        n_tracers: Tracers N_t (0 allowed: a filament alone).
        kappa: Bending stiffness κ (kT per rad²).
        f_p: Active force per bead (kT/σ).
        arena_diameter: Arena diameter D (σ).
        n_reinjectors: Triangular re-injectors around the wall.
        seed: Random seed of the initial state and of the noise.
        record_every: Time between recorded frames (τ̃); a whole number of steps dt (another
            value is rounded to the nearest, and /arena says the rounded one).
        length_unit_m: σ in metres.
        time_unit_s: τ̃ in seconds.
        dt: Time step (τ̃).
        tracer_diameter: Tracer diameter (σ).
        tracer_gamma: Tracer friction (γ of a bead = 1).
        k_bond: Bond force constant k_b of U = (k_b/2)(r − 1)² (kT/σ²).
        kT: Temperature of the beads' noise (tracers are athermal).
        skin: Verlet-list skin (σ).
        topology: ``linear``, ``split_tail``, ``starfish``, ``snake`` or ``scoop``.
        topology_args: Extra arguments of the topology builder (branch, arms, head_f_p, …).
        preset: Name of the preset these parameters came from.
    """

    n_beads: int = 37
    n_tracers: int = 600
    kappa: float = 1.0
    f_p: float = 1.0
    arena_diameter: float = 50.0
    n_reinjectors: int = 12
    seed: int = 0
    record_every: float = 1.0
    length_unit_m: float = 1e-3
    time_unit_s: float = 1.0
    dt: float = 1e-4
    tracer_diameter: float = 0.5
    tracer_gamma: float = 10.0
    k_bond: float = 4000.0
    kT: float = 1.0
    skin: float = 0.3
    topology: str = "linear"
    topology_args: dict[str, Any] = field(default_factory=dict)
    preset: str = "custom"

    def validate(self) -> SimParams:
        """Check ranges; returns ``self``.

        Raises:
            ParameterError: A value is out of range.
        """
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if f.type in ("int", int):
                if not is_whole(value):
                    raise ParameterError(f"{f.name} must be a whole number, got {value!r}")
                setattr(self, f.name, whole(value))
            if f.type in ("float", float) and not is_real(value):
                raise ParameterError(f"{f.name} must be a finite number, got {value!r}")
        for name, (low, high, above) in RANGES.items():
            if not in_range(getattr(self, name), low, high, positive=above):
                raise ParameterError(f"{name} must be {range_words(low, high, positive=above)}, "
                                     f"got {getattr(self, name)!r}")
        if self.topology not in TOPOLOGIES:
            raise ParameterError(f"topology {self.topology!r} is not one of "
                                 f"{', '.join(TOPOLOGIES)}")
        if self.n_beads + 3 > self.arena_diameter:
            raise ParameterError(f"a filament of {self.n_beads} beads does not fit in an arena "
                                 f"of diameter {self.arena_diameter} σ")
        if self.record_every < self.dt:
            raise ParameterError("record_every must be at least one time step dt")
        steps = self.record_every / self.dt  # frames come every whole number of steps
        if abs(steps - round(steps)) > 1e-6 * steps:  # said as recorded (/arena, the bag)
            self.record_every = round(steps) * self.dt
        if not isinstance(self.topology_args, dict):
            raise ParameterError("topology_args must be a mapping")
        # The tracers must fit: at most half the arena's area covered (random placement
        # fails well before close packing).
        ratio = self.tracer_diameter / self.arena_diameter
        if self.n_tracers and ratio > math.sqrt(MAX_TRACER_COVER / self.n_tracers):
            raise ParameterError(
                f"{self.n_tracers} tracers of diameter {self.tracer_diameter:g} σ do not fit in "
                f"an arena of {self.arena_diameter:g} σ (at most "
                f"{int(MAX_TRACER_COVER / ratio**2) if ratio < 1 else 0} fit)")
        return self

    def with_updates(self, updates: dict[str, Any]) -> SimParams:
        """A copy with ``updates`` applied (keys must be fields)."""
        names = {f.name for f in dataclasses.fields(self)}
        unknown = sorted(set(updates) - names)
        if unknown:
            raise ParameterError(f"unknown parameter(s): {', '.join(unknown)}; "
                                 f"known: {', '.join(sorted(names))}")
        return dataclasses.replace(self, **updates)

    def to_dict(self) -> dict[str, Any]:
        """Plain dictionary (JSON-ready)."""
        return dataclasses.asdict(self)


#: Ranges beyond which a value is a mistyped number (or another unit): the cell grid of an
#: arena of 10⁵ σ needs 150 GiB, a σ of 10³⁰⁰ m overflows the bag's nanosecond stamps.
#: Each number's range, (minimum, maximum, above zero): validate() checks them, and sim_node's
#: parameter descriptors show them (``ros2 param describe``). A size past its maximum would
#: only exhaust memory or time.
RANGES: dict[str, tuple[float | None, float | None, bool]] = {
    "n_beads": (1, None, False), "n_tracers": (0, None, False),
    "n_reinjectors": (0, 10_000, False), "kappa": (0, None, False), "f_p": (0, None, False),
    "kT": (0, None, False), "seed": (0, 2**63 - 1, False),
    "arena_diameter": (None, 5000.0, True), "record_every": (None, 1e9, True),
    "length_unit_m": (1e-12, 1e6, False), "time_unit_s": (1e-12, 1e6, False),
    "dt": (1e-9, 1.0, False), "tracer_diameter": (None, None, True),
    "tracer_gamma": (None, None, True), "k_bond": (None, None, True),
    "skin": (None, None, True),
}

#: Largest N_t d² / D² (the tracers' area over the arena's, both times 4/π) that is accepted.
MAX_TRACER_COVER = 0.5

#: The most time steps one run may take: about a week of one core at 200 000 steps/s.
MAX_STEPS = 10**11


def field_docs() -> dict[str, str]:
    """Each ``SimParams`` field's description, from its docstring's ``Attributes`` section
    (one place for the words: the API reference and ``ros2 param describe`` show the same)."""
    docs: dict[str, str] = {}
    name = None
    lines = (SimParams.__doc__ or "").split("Attributes:", 1)[1].splitlines()
    for line in lines:
        head, sep, text = line.strip().partition(": ")
        indent = len(line) - len(line.lstrip())
        if sep and indent == 8 and head.isidentifier():
            name, docs[head] = head, text
        elif name and line.strip():
            docs[name] += " " + line.strip()
    return docs


def steps_in(duration: float, dt: float, *, name: str = "duration") -> int:
    """The number of time steps of ``dt`` in ``duration`` (both τ̃), refused past
    :data:`MAX_STEPS` (``duration: 1e300`` is a mistyped number, not a run).

    Raises:
        ParameterError: Not a positive finite number, less than one step, or more than
            MAX_STEPS steps.
    """
    if not (duration > 0 and math.isfinite(duration)):
        raise ParameterError(f"{name} must be a positive number of τ̃, got {duration}")
    if duration / dt > MAX_STEPS:  # before int(): 1e308 / 1e-4 is infinite
        many = f"{duration / dt:.3g}" if math.isfinite(duration / dt) else "over 1e308"
        raise ParameterError(f"{name} {duration:g} τ̃ is {many} steps of dt = {dt:g} τ̃; "
                             f"at most {MAX_STEPS:.0e} (about a week of one core)")
    steps = int(round(duration / dt))
    if steps < 1:
        raise ParameterError(f"{name} {duration:g} τ̃ is less than one time step "
                             f"(dt = {dt:g} τ̃)")
    return steps


def coerce_updates(updates: dict[str, Any], base: SimParams, *,
                   where: str = "") -> dict[str, Any]:
    """Parameter values from YAML (a sweep file's ``set`` and ``grid``), typed as ``base``'s
    fields: whole numbers (``6e2`` too) for int fields, finite numbers for float fields, text
    for text, a mapping for ``topology_args``.

    Raises:
        ParameterError: An unknown key or a value of the wrong type, named with ``where``.
    """
    names = {f.name: type(getattr(base, f.name)) for f in dataclasses.fields(base)}
    out: dict[str, Any] = {}
    for key, value in updates.items():
        if key == "preset":
            raise ParameterError(f"{where}preset would only relabel the runs; it is the sweep "
                                 "file's own key (preset: NAME)")
        if key not in names:
            near = difflib.get_close_matches(str(key), list(names), n=1)
            raise ParameterError(f"{where}unknown parameter {key!r}"
                                 + (f"; did you mean {near[0]!r}?" if near else ""))
        kind = names[key]
        ok = False
        typed = value
        if kind is int:
            typed = whole(value)
            ok = typed is not None
        elif kind is float and is_real(value):
            ok, typed = True, float(value)
        elif kind is str or kind is dict:
            ok = isinstance(value, kind)
        if not ok:
            what = {int: "a whole number", float: "a finite number", str: "text",
                    dict: "a mapping"}.get(kind, kind.__name__)
            raise ParameterError(f"{where}{key} must be {what}, got {value!r}")
        out[key] = typed
    return out


def parse_set(items: list[str], base: SimParams) -> dict[str, Any]:
    """Turn ``key=value`` strings into typed updates of ``base``'s fields.

    Integers accept ``600`` or ``6e2``; ``topology_args`` takes JSON.

    Raises:
        ParameterError: Malformed item, unknown key or a value of the wrong type.
    """
    names = {f.name for f in dataclasses.fields(base)}
    out: dict[str, Any] = {}
    for item in items:
        key, sep, text = item.partition("=")
        key = key.strip().replace("-", "_")
        if not sep:
            raise ParameterError(f"--set takes key=value, got {item!r}")
        if key not in names:
            raise ParameterError(f"unknown --set key {key!r}; known: {', '.join(sorted(names))}")
        if key in out:
            raise ParameterError(f"--set {key} is given twice")
        if key == "preset":
            raise ParameterError("--set preset would only relabel the run; use --preset")
        out[key] = _convert(key, text.strip(), type(getattr(base, key)))
    return out


def _convert(key: str, text: str, kind: type) -> Any:
    if kind is dict:
        try:
            value = json.loads(text)
        except (json.JSONDecodeError, RecursionError) as err:
            why = err.msg if isinstance(err, json.JSONDecodeError) else "nested too deep"
            raise ParameterError(f"--set {key} takes a JSON object such as "
                                 f"'{{\"branch\": 3}}'; {text!r} is not JSON ({why})") from None
        if not isinstance(value, dict):
            raise ParameterError(f"--set {key} takes a JSON object such as "
                                 f"'{{\"branch\": 3}}', got {text!r}")
        return value
    if kind is str:
        return text
    try:
        return parse_whole(text) if kind is int else parse_real(text)
    except ValueError as err:
        raise ParameterError(f"--set {key} {err}") from None
