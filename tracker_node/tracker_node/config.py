"""The ``track`` configuration: what the camera sees, in the design's keys, from YAML."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from bags.contract import SYSTEMS
from bags.errors import FilamentLabError
from bags.yamlfile import load_yaml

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
    extra: dict[str, Any] = field(default_factory=dict)

    @classmethod
    def from_dict(cls, data: Any, *, source: str = "config") -> TrackConfig:
        """Validate a decoded configuration.

        Raises:
            TrackConfigError: A key is missing or a value is out of range.
        """
        if not isinstance(data, dict):
            raise TrackConfigError(f"{source}: a tracking configuration is a mapping")
        missing = [k for k in REQUIRED if k not in data]
        if missing:
            raise TrackConfigError(f"{source}: missing keys {', '.join(missing)}")
        if data["system"] not in SYSTEMS:
            raise TrackConfigError(f"{source}: system must be one of {', '.join(SYSTEMS)}")
        for key in ("arena_diameter_m", "tracer_diameter_m", "bead_diameter_m"):
            if not (isinstance(data[key], (int, float)) and data[key] > 0):
                raise TrackConfigError(f"{source}: {key} must be a positive number")
        if not (isinstance(data["n_beads"], int) and data["n_beads"] >= 2):
            raise TrackConfigError(f"{source}: n_beads must be an integer >= 2")
        for key in ("chain_hsv", "tracer_hsv"):
            bounds = data[key]
            if not (isinstance(bounds, list) and len(bounds) == 2
                    and all(isinstance(b, list) and len(b) == 3 for b in bounds)):
                raise TrackConfigError(f"{source}: {key} must be [[h, s, v], [h, s, v]]")
        known = {f for f in cls.__dataclass_fields__} - {"extra"}
        values = {k: v for k, v in data.items() if k in known}
        values["chain_hsv"] = tuple(tuple(int(x) for x in b) for b in data["chain_hsv"])
        values["tracer_hsv"] = tuple(tuple(int(x) for x in b) for b in data["tracer_hsv"])
        if values.get("tracer_shape", "disc") not in ("disc", "square"):
            raise TrackConfigError(f"{source}: tracer_shape must be disc or square")
        return cls(**values, extra={k: v for k, v in data.items() if k not in known})


def load_config(path: Path) -> TrackConfig:
    """Read a YAML tracking configuration."""
    data = load_yaml(path, error=TrackConfigError, what="configuration file")
    config = TrackConfig.from_dict(data, source=str(path))
    if config.calibration:
        resolved = (path.parent / config.calibration).resolve()
        if not resolved.is_file():
            raise TrackConfigError(f"{path}: calibration file {resolved} does not exist")
        config = dataclasses.replace(config, calibration=str(resolved))
    return config
