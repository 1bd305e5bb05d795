"""Where tracers sit and how fast the filament crosses: ⟨r⟩ and t*.

⟨r⟩ is the mean tracer distance from the arena centre, compared with the uniform value 2R/3
and the fully centralised value d_p √N_t / 3 (main text). t* = D / v̄ with v̄ the mean
centre-of-mass speed of the filament (total path over total time of consecutive frames).
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True)
def _mean_radius(xy: np.ndarray) -> float:
    total = 0.0
    for i in range(xy.shape[0]):
        total += np.sqrt(xy[i, 0] * xy[i, 0] + xy[i, 1] * xy[i, 1])
    return total / xy.shape[0]


def mean_radius(tracers_m: np.ndarray) -> float:
    """⟨r⟩ (m): mean distance of the tracers, shape (N_t, 2), from the origin; NaN if none."""
    if len(tracers_m) == 0:
        return float("nan")
    return float(_mean_radius(np.ascontiguousarray(tracers_m, dtype=np.float64)))


def uniform_radius_m(arena_radius_m: float) -> float:
    """⟨r⟩ of tracers spread uniformly over a disc of radius R: 2R/3."""
    return 2.0 * arena_radius_m / 3.0


def centralised_radius_m(tracer_diameter_m: float, n_tracers: int) -> float:
    """⟨r⟩ of all tracers packed in one central cluster: d_p √N_t / 3."""
    return tracer_diameter_m * np.sqrt(n_tracers) / 3.0


class CentreOfMassSpeed:
    """Mean centre-of-mass speed v̄ of the filament over a stream of frames, and t*."""

    def __init__(self) -> None:
        self._path_m = 0.0
        self._time_s = 0.0
        self._last: tuple[float, np.ndarray] | None = None

    def __repr__(self) -> str:
        return "CentreOfMassSpeed()"

    def push(self, t_s: float, beads_m: np.ndarray, com_m: np.ndarray | None = None) -> None:
        """Add the chain, shape (N, 2), m, at time ``t_s`` (s); ``com_m`` if already known."""
        if len(beads_m) == 0:
            return
        com = beads_m.mean(axis=0) if com_m is None else com_m
        if self._last is not None and t_s > self._last[0]:
            self._path_m += float(np.hypot(*(com - self._last[1])))
            self._time_s += t_s - self._last[0]
        self._last = (t_s, com)

    @property
    def speed_m_s(self) -> float | None:
        """v̄ (m/s); None before two frames."""
        return self._path_m / self._time_s if self._time_s > 0 else None

    def t_star_s(self, arena_diameter_m: float) -> float | None:
        """t* = D / v̄ (s); None if the filament never moved."""
        v = self.speed_m_s
        return arena_diameter_m / v if v else None
