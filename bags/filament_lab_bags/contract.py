"""The topic contract of ../shared/docs/design.md: names, message types and the /arena schema.

Sources (simulator, tracker, sweeping model) and sinks (analysis, recorder, reprocess) agree on
what is here and nothing else, so a bag written by any source reprocesses unchanged.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any

from .errors import ContractError
from .values import is_real, is_whole, whole

CHAIN_TOPIC = "/chain"
TRACERS_TOPIC = "/tracers"
ARENA_TOPIC = "/arena"
CLOCK_TOPIC = "/clock"

POSE_ARRAY = "geometry_msgs/msg/PoseArray"
STRING = "std_msgs/msg/String"
CLOCK = "rosgraph_msgs/msg/Clock"

TOPIC_TYPES: dict[str, str] = {
    CHAIN_TOPIC: POSE_ARRAY,
    TRACERS_TOPIC: POSE_ARRAY,
    ARENA_TOPIC: STRING,
    CLOCK_TOPIC: CLOCK,
}


def channel_problem(topic: str, schema_name: str, encoding: str) -> str | None:
    """Why a bag's channel cannot carry ``topic`` (another encoding than CDR, or a contract
    topic of another type than the contract's); None when it can. ``schema_name`` may be
    written with or without ``/msg/`` (mcap-ros2-support writes ``geometry_msgs/PoseArray``)."""
    if encoding != "cdr":
        return (f"{topic} is encoded as {encoding or 'nothing'!s}, not CDR (a ROS 2 bag's "
                "encoding)")
    want = TOPIC_TYPES.get(topic)
    if want is not None and schema_name.replace("/msg/", "/") != want.replace("/msg/", "/"):
        return f"{topic} holds {schema_name or 'a type without a name'}, not {want}"
    return None


FRAME_ID = "arena"
SYSTEMS = ("sim", "robot", "worm", "toy")

_POSITIVE_LENGTHS = ("arena_diameter_m", "tracer_diameter_m", "bead_diameter_m")
_REQUIRED = (
    "system",
    *_POSITIVE_LENGTHS,
    "n_tracers",
    "n_beads",
    "contour_length_m",
)


@dataclass(frozen=True)
class Arena:
    """The experiment description carried by /arena (latched), in SI units.

    Attributes:
        system: One of ``sim``, ``robot``, ``worm``, ``toy``.
        arena_diameter_m: Arena diameter D (m); for the sweeping model the box side.
        tracer_diameter_m: Passive particle diameter d_p (m).
        n_tracers: Number of tracers N_t (may be 0: a filament alone).
        bead_diameter_m: Filament width (m), the bead or bot diameter.
        n_beads: Number of beads or bots N (at least 1).
        contour_length_m: Contour length ℓ_c = (N − 1)·b (m).
        extra: Every other key (source parameters: kappa, f_p, seed, preset, calibration …).
    """

    system: str
    arena_diameter_m: float
    tracer_diameter_m: float
    n_tracers: int
    bead_diameter_m: float
    n_beads: int
    contour_length_m: float
    extra: dict[str, Any] = field(default_factory=dict)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Arena:
        """Validate a decoded /arena dictionary.

        Raises:
            ContractError: A required key is missing or a value is out of range.
        """
        if not isinstance(data, dict):
            raise ContractError("/arena is not a JSON object")
        missing = [key for key in _REQUIRED if key not in data]
        if missing:
            raise ContractError(f"/arena lacks required keys: {', '.join(missing)}")
        if data["system"] not in SYSTEMS:
            raise ContractError(
                f"/arena system {data['system']!r} is not one of {', '.join(SYSTEMS)}"
            )
        values: dict[str, Any] = {"system": data["system"]}
        for key in _POSITIVE_LENGTHS:
            values[key] = _number(data, key)
            if not values[key] > 0:
                raise ContractError(f"/arena {key} must be positive, got {data[key]!r}")
            if not 1e-12 <= values[key] <= 1e12:  # metres: a mistyped number, not an arena
                raise ContractError(f"/arena {key} = {values[key]:g} m lies outside "
                                    "1e-12…1e12 m")
        for key in ("tracer_diameter_m", "bead_diameter_m"):
            if key in values and not values[key] < values["arena_diameter_m"] / 2:
                raise ContractError(f"/arena {key} = {values[key]:g} m is not smaller than half "
                                    f"the arena ({values['arena_diameter_m']:g} m)")
        for key, least in (("n_tracers", 0), ("n_beads", 1)):
            value = data[key]
            if not is_whole(value) or value < least:
                raise ContractError(f"/arena {key} must be an integer >= {least}, got {value!r}")
            if value > MAX_COUNTS[key]:  # arrays of that size do not exist: a mistyped number
                raise ContractError(f"/arena {key} = {value:g} is past any arena's (at most "
                                    f"{MAX_COUNTS[key]:,})")
            values[key] = whole(value)
        values["contour_length_m"] = _number(data, "contour_length_m")
        if values["contour_length_m"] < 0 or (
            values["n_beads"] > 1 and values["contour_length_m"] == 0
        ):
            raise ContractError(
                f"/arena contour_length_m must be positive, got {data['contour_length_m']!r}"
            )
        if values["contour_length_m"] and not 1e-12 <= values["contour_length_m"] <= 1e12:
            raise ContractError(f"/arena contour_length_m = {values['contour_length_m']:g} m "
                                "lies outside 1e-12…1e12 m")
        extra = {key: value for key, value in data.items() if key not in _REQUIRED}
        return cls(**values, extra=extra)

    @classmethod
    def from_json(cls, text: str) -> Arena:
        """Parse and validate the JSON payload of an /arena message."""
        try:
            data = json.loads(text)
        except json.JSONDecodeError as err:
            raise ContractError(f"/arena is not valid JSON: {err.msg}") from None
        return cls.from_dict(data)

    def to_dict(self) -> dict[str, Any]:
        """The flat dictionary published on /arena."""
        out = {key: getattr(self, key) for key in _REQUIRED}
        out.update(self.extra)
        return out

    def to_json(self) -> str:
        """The JSON payload of an /arena message."""
        return json.dumps(self.to_dict(), sort_keys=True)

    @property
    def arena_radius_m(self) -> float:
        """Arena radius D/2 (m)."""
        return self.arena_diameter_m / 2


#: The most beads and tracers an /arena may declare: a chain of bots or a simulated polymer
#: has tens to thousands of beads, an arena thousands of tracers.
MAX_COUNTS = {"n_beads": 100_000, "n_tracers": 10_000_000}


def _number(data: dict[str, Any], key: str) -> float:
    value = data[key]
    if not is_real(value):
        raise ContractError(f"/arena {key} must be a finite number, got {value!r}")
    return float(value)
