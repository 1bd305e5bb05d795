"""The ``track`` configuration: what the camera sees, in the design's keys, from YAML."""

from __future__ import annotations

import dataclasses
import difflib
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from filament_lab_bags.contract import SYSTEMS
from filament_lab_bags.errors import FilamentLabError
from filament_lab_bags.values import is_real, is_whole, whole
from filament_lab_bags.yamlfile import load_yaml

REQUIRED = ("system", "arena_diameter_m", "tracer_diameter_m", "bead_diameter_m", "n_beads",
            "chain_hsv", "tracer_hsv")


class TrackConfigError(FilamentLabError):
    """The tracking configuration is missing, malformed or incomplete."""


@dataclass(frozen=True)
class TrackConfig:
    """Tracking parameters (SI units; HSV bounds in OpenCV's 0–179 / 0–255 / 0–255).

    Attributes:
        system: ``robot``, ``worm``, ``sim`` or ``toy``.
        arena_diameter_m: Inner diameter of the arena (m): sets metres per pixel.
        tracer_diameter_m: Tracer size (m): a disc's diameter or a cube's side.
        bead_diameter_m: Filament width (m).
        n_beads: Points the midline is resampled to (bots, or worm segments).
        chain_hsv: ``[[h, s, v], [h, s, v]]`` lower and upper bounds of the filament's colour.
        tracer_hsv: The same for the tracers.
        tracer_shape: ``disc`` or ``square`` (the footprint seen from above).
        wall_margin: Fraction of the radius masked inside the wall (the wall itself is dark).
            Keep it below (tracer radius / arena radius), or tracers against the wall are lost.
        gap_close: Gaps up to this fraction of the filament width are closed (between bots).
        fps: Frame rate if the video does not carry one.
        blur_px: Gaussian blur before thresholding (pixels, 0 = none) for noisy cameras.
        calibration: Camera calibration YAML (``filament-lab calibrate``), relative to the
            configuration file; frames are undistorted before tracking.
        n_tracers: Tracers in the arena, when known (0: not given). Each frame's per-blob
            counts are then rounded to this total where the blobs allow, and ``track`` reports
            the per-frame count against it.
        extra: Every other key, stored in /arena.
    """

    system: str
    arena_diameter_m: float
    tracer_diameter_m: float
    bead_diameter_m: float
    n_beads: int
    chain_hsv: tuple
    tracer_hsv: tuple
    tracer_shape: str = "disc"
    wall_margin: float = 0.005
    gap_close: float = 0.6
    fps: float = 0.0
    blur_px: int = 0
    calibration: str = ""
    n_tracers: int = 0
    extra: dict[str, Any] = field(default_factory=dict)
    #: What was read other than as written (a hue of 180 read as 179), for the caller to say.
    notes: tuple[str, ...] = field(default=(), compare=False)

    @classmethod
    def from_dict(cls, data: Any, *, source: str = "config") -> TrackConfig:
        """Validate a decoded configuration.

        Raises:
            TrackConfigError: A key is missing or unknown (named with the nearest known one), or
                a value is of the wrong type or out of range.
        """
        if not isinstance(data, dict):
            raise TrackConfigError(f"{source}: a tracking configuration is a mapping")
        known = [f for f in cls.__dataclass_fields__ if f not in ("extra", "notes")]
        for key in data:
            if key not in known and key not in EXTRA_KEYS:
                near = difflib.get_close_matches(str(key), [*known, *EXTRA_KEYS], n=1)
                hint = f"; did you mean {near[0]!r}?" if near else ""
                raise TrackConfigError(f"{source}: unknown key {key!r}{hint} (lab notes go "
                                       "under 'metadata')")
        missing = [k for k in REQUIRED if k not in data]
        if missing:
            raise TrackConfigError(f"{source}: missing keys {', '.join(missing)}")
        if data["system"] not in SYSTEMS:
            raise TrackConfigError(f"{source}: system must be one of {', '.join(SYSTEMS)}")
        for key in ("arena_diameter_m", "tracer_diameter_m", "bead_diameter_m"):
            # A micron to a kilometre: beyond that a number was mistyped (or is in the wrong
            # unit), and pixel arithmetic overflows.
            _number(data[key], key, source, low=1e-6, high=1e3)
        if "contour_length_m" in data:
            _number(data["contour_length_m"], "contour_length_m", source, low=1e-6,
                    high=1e3)
        if not (is_whole(data["n_beads"]) and 2 <= data["n_beads"] <= MAX_BEADS):
            raise TrackConfigError(f"{source}: n_beads must be an integer from 2 to "
                                   f"{MAX_BEADS}, got {data['n_beads']!r}")
        for key in ("tracer_diameter_m", "bead_diameter_m"):
            if not data[key] < 0.5 * data["arena_diameter_m"]:
                raise TrackConfigError(f"{source}: {key} = {data[key]!r} is not smaller than "
                                       f"half the arena ({data['arena_diameter_m']!r} m across)")
        notes = []
        for key in ("chain_hsv", "tracer_hsv"):
            _hsv(data[key], key, source)
            if data[key][1][0] == 180:
                notes.append(f"{key}: an upper hue of 180 (as OpenCV tutorials write it) is read "
                             "as 179, OpenCV's top hue: the same pixels")
        if data.get("tracer_shape", "disc") not in ("disc", "square"):
            raise TrackConfigError(f"{source}: tracer_shape must be disc or square")
        if "wall_margin" in data:
            _number(data["wall_margin"], "wall_margin", source, low=0.0, high=0.5)
        if "gap_close" in data:  # a fraction of the width: more than a few widths joins all
            _number(data["gap_close"], "gap_close", source, low=0.0, high=5.0)
        if "fps" in data:
            _number(data["fps"], "fps", source, low=0.0, high=10_000.0)
        if "blur_px" in data and not (is_whole(data["blur_px"]) and 0 <= data["blur_px"] <= 99):
            raise TrackConfigError(f"{source}: blur_px must be a whole number of pixels, 0–99")
        if "n_tracers" in data:
            most = int((data["arena_diameter_m"] / data["tracer_diameter_m"]) ** 2)
            if not (is_whole(data["n_tracers"]) and 0 <= data["n_tracers"] <= most):
                raise TrackConfigError(f"{source}: n_tracers must be a whole number from 0 (not "
                                       f"known) to {most} (tracers of that diameter that fit "
                                       f"the arena), got {data['n_tracers']!r}")
        if "calibration" in data and not (isinstance(data["calibration"], str)
                                          and data["calibration"].strip()):
            raise TrackConfigError(f"{source}: calibration must be a file name (leave the key "
                                   f"out to track without one), got {data['calibration']!r}")
        if not isinstance(data.get("metadata", {}), dict):
            raise TrackConfigError(f"{source}: metadata must be a mapping")
        values = {k: v for k, v in data.items() if k in known}
        for key in ("arena_diameter_m", "tracer_diameter_m", "bead_diameter_m", "wall_margin",
                    "gap_close", "fps"):
            if key in values:
                values[key] = float(values[key])
        for key in ("n_beads", "blur_px", "n_tracers"):
            if key in values:
                values[key] = whole(values[key])
        for key in ("chain_hsv", "tracer_hsv"):
            values[key] = tuple(tuple(min(int(x), 179) if i == 0 else int(x)
                                      for i, x in enumerate(b)) for b in data[key])
        return cls(**values, extra={k: v for k, v in data.items() if k not in known},
                   notes=tuple(notes))


#: The most midline points a configuration may ask for: a chain of bots or a worm has tens.
MAX_BEADS = 10_000

#: Keys beyond the fields, copied into /arena: a measured contour length, and lab notes.
EXTRA_KEYS = ("contour_length_m", "metadata")


def _number(value: Any, key: str, source: str, *, low: float, high: float = math.inf,
            low_open: bool = False) -> None:
    ok = (is_real(value) and (value > low if low_open else value >= low)
          and value <= high)
    if not ok:
        span = f"above {low:g}" if low_open else f"at least {low:g}"
        if math.isfinite(high):
            span += f" and at most {high:g}"
        raise TrackConfigError(f"{source}: {key} must be a number {span}, got {value!r}")


def _hsv(bounds: Any, key: str, source: str) -> None:
    shape_ok = (isinstance(bounds, list) and len(bounds) == 2
                and all(isinstance(b, list) and len(b) == 3 and all(is_whole(x) for x in b)
                        for b in bounds))
    if not shape_ok:
        raise TrackConfigError(f"{source}: {key} must be [[h, s, v], [h, s, v]] (whole numbers)")
    for top, bound in zip((179, 180), bounds):  # an upper hue of 180 means "to the top"
        if not (0 <= bound[0] <= top and 0 <= bound[1] <= 255 and 0 <= bound[2] <= 255):
            raise TrackConfigError(f"{source}: {key}: OpenCV's HSV is h 0–179 (180 as an upper "
                                   f"bound), s and v 0–255, got {bound}")
    if any(lo > hi for lo, hi in zip(bounds[0], bounds[1])):
        raise TrackConfigError(f"{source}: {key}: a lower bound is above its upper bound")


def load_config(path: Path) -> TrackConfig:
    """Read a YAML tracking configuration."""
    data = load_yaml(path, error=TrackConfigError, what="configuration file")
    config = TrackConfig.from_dict(data, source=str(path))
    if config.calibration:
        try:
            resolved = (path.parent / config.calibration).resolve()
            exists = resolved.is_file()
        except (OSError, ValueError):  # a NUL byte, a name too long
            exists = False
        if not exists:
            raise TrackConfigError(f"{path}: calibration file {config.calibration!r} does not "
                                   "exist")
        config = dataclasses.replace(config, calibration=str(resolved))
    return config
