"""Where tracers sit and how fast the filament crosses: ⟨r⟩ and t*, under three readings.

⟨r⟩ is the mean tracer distance from the arena centre, compared with the uniform value 2R/3
and the fully centralised value d_p √N_t / 3 (main text, .tex line 155).

t* is "the characteristic time of one full passage of the filament's center-of-mass across the
arena" (.tex lines 71, 149: one value per system, ≈ 70 τ̃ for the simulations). Three readings:

- **passage** (the default, the paper's words): the centre of mass's transits measured directly
  (:func:`passage_times`): the time from leaving the outer band r ≥ 0.9 r_max to reaching it
  again after passing within r_max/2 of the centre, r_max the largest distance the centre of
  mass reached; t* is the median transit;
- **ballistic**: D / v̄, v̄ the centre of mass's ballistic speed (below);
- **contour**: D / v_∥, v_∥ the mean bead speed along the contour, toward the head
  (:class:`ContourSpeed`): the speed the active force drives, f_p/γ for a straight chain.

v̄ is the ballistic speed of the centre of mass, from its mean squared displacement,
MSD(Δ) = 4 D_cm Δ + v̄² Δ² fitted over the lags up to where the MSD is most ballistic (its
log-log slope highest). The path length over consecutive frames, the obvious estimate, is
not a speed: thermal jitter adds to it at fine sampling and curvature is cut at coarse
sampling. On one simulated run (N = 37, κ = 1) it gave t* from 54 τ̃ (frames every 0.1 τ̃) to
227 τ̃ (every 10 τ̃); the MSD speed gives 203–204 τ̃ for every interval up to 2 τ̃
(docs/analysis.md). When the frames are too sparse to show the ballistic regime (the slope
peaks at the first lag below the ballistic 2), t* is reported with ``resolved`` false: it is
then biased high.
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
    """Ballistic centre-of-mass speed v̄ of the filament over a stream of frames, and t*.

    Args:
        max_samples: Centre-of-mass samples kept; past this, every other one is dropped (the
            shortest lag doubles, so keep it below the ballistic time).
    """

    def __init__(self, *, max_samples: int = 200_000) -> None:
        self.max_samples = max_samples
        self._t: list[float] = []
        self._xy: list[np.ndarray] = []
        self._path_m = 0.0
        self._time_s = 0.0
        self._fit: tuple[int, tuple[float | None, bool]] | None = None

    def __repr__(self) -> str:
        return f"CentreOfMassSpeed(max_samples={self.max_samples!r})"

    def push(self, t_s: float, beads_m: np.ndarray, com_m: np.ndarray | None = None) -> None:
        """Add the chain, shape (N, 2), m, at time ``t_s`` (s); ``com_m`` if already known."""
        if len(beads_m) == 0:
            return
        com = np.asarray(beads_m.mean(axis=0) if com_m is None else com_m, dtype=np.float64)
        if self._t and not t_s > self._t[-1]:
            return
        if self._t:
            self._path_m += float(np.hypot(*(com - self._xy[-1])))
            self._time_s += t_s - self._t[-1]
        self._t.append(float(t_s))
        self._xy.append(com)
        self._fit = None
        if len(self._t) > self.max_samples:
            self._t, self._xy = self._t[::2], self._xy[::2]

    @property
    def path_speed_m_s(self) -> float | None:
        """Path length over consecutive frames per unit time (m/s): depends on the frame
        interval (module docstring); for comparison only."""
        return self._path_m / self._time_s if self._time_s > 0 else None

    def _ballistic(self) -> tuple[float | None, bool]:
        n = len(self._t)
        if self._fit is not None and self._fit[0] == n:
            return self._fit[1]
        result: tuple[float | None, bool] = (None, False)
        if n >= 2 and self._path_m > 0:
            t = np.asarray(self._t)
            xy = np.asarray(self._xy)
            lags = np.unique(np.round(np.geomspace(1, max(n // 10, 2), 30)).astype(int))
            lags = lags[lags < n]
            tau = np.array([np.mean(t[k:] - t[:-k]) for k in lags])
            msd = np.array([np.mean(np.sum((xy[k:] - xy[:-k]) ** 2, axis=1)) for k in lags])
            if len(lags) == 1 or not np.all(msd > 0):
                speed = float(np.sqrt(msd[0]) / tau[0]) if msd[0] > 0 else None
                result = (speed, False)
            else:
                slope = np.gradient(np.log(msd), np.log(tau))
                top = int(np.argmax(slope[: max(len(slope) // 2, 2)]))
                use = slice(0, max(top + 2, 2))
                design = np.column_stack([tau[use], tau[use] ** 2]) / msd[use, None]
                coef = np.linalg.lstsq(design, np.ones(len(tau[use])), rcond=None)[0]
                if coef[1] > 0:
                    # Resolved: the slope rises to a peak inside the lags, or is already
                    # ballistic (≈ 2) at the shortest one (a motion without jitter).
                    result = (float(np.sqrt(coef[1])), bool(top >= 1 or slope[0] >= 1.9))
                else:  # no ballistic part resolved: the largest fitted lag's mean speed
                    last = use.stop - 1
                    result = (float(np.sqrt(msd[last]) / tau[last]), False)
        self._fit = (n, result)
        return result

    @property
    def speed_m_s(self) -> float | None:
        """v̄ (m/s), the ballistic speed of the MSD fit; None before two frames or for a
        filament that never moved."""
        return self._ballistic()[0]

    @property
    def resolved(self) -> bool:
        """Whether the frames resolve the ballistic regime (else v̄ is biased low, t* high)."""
        return self._ballistic()[1]

    def t_star_s(self, arena_diameter_m: float) -> float | None:
        """t* = D / v̄ (s); None if the filament never moved."""
        v = self.speed_m_s
        return arena_diameter_m / v if v else None


#: The outer band of a wall visit and the inner disc a passage crosses, as fractions of the
#: largest distance from the centre the centre of mass reached.
OUTER_BAND = 0.9
INNER_DISC = 0.5


def passage_times(t_s: np.ndarray, com_m: np.ndarray) -> np.ndarray:
    """The centre of mass's wall-to-wall transits across the arena (s), shape (n_passages,).

    A wall visit is a stretch with r ≥ ``OUTER_BAND`` · r_max; visits not separated by a pass
    within ``INNER_DISC`` · r_max of the centre are one visit (a slide along the wall). A transit
    is the time from the end of one visit to the start of the next. The arena centre is the
    origin of ``com_m``, shape (n, 2), m; NaN rows are skipped.
    """
    t = np.asarray(t_s, dtype=np.float64)
    xy = np.asarray(com_m, dtype=np.float64).reshape(-1, 2)
    keep = np.isfinite(t) & np.isfinite(xy).all(axis=1)
    t, r = t[keep], np.hypot(xy[keep, 0], xy[keep, 1])
    if len(t) < 3 or not r.max() > 0:
        return np.zeros(0)
    zone = np.where(r >= OUTER_BAND * r.max(), 1, np.where(r <= INNER_DISC * r.max(), -1, 0))
    marks = np.nonzero(zone)[0]  # frames in the band (1) or in the disc (−1)
    z = zone[marks]
    turn = np.nonzero(z[1:] != z[:-1])[0]  # marks[turn] is the last frame before a change
    leave = turn[z[turn] == 1]  # the last band frame before the disc
    arrive = turn[z[turn] == -1] + 1  # the first band frame after the disc
    arrive = arrive[arrive > leave[0]] if len(leave) else arrive[:0]
    n = len(arrive)  # band and disc alternate, so each arrival follows one departure
    return t[marks[arrive]] - t[marks[leave[:n]]]


def passage_t_star_s(t_s: np.ndarray, com_m: np.ndarray) -> float | None:
    """t* under the paper's reading: the median wall-to-wall transit of the centre of mass
    (s); None with fewer than two transits."""
    transits = passage_times(t_s, com_m)
    return float(np.median(transits)) if len(transits) >= 2 else None


class ContourSpeed:
    """Mean bead speed along the contour, toward the head (m/s), over a stream of chains.

    Each pair of consecutive frames gives every bead's displacement projected on its tangent
    at the first frame (central differences, one-sided at the ends; the chain is head first,
    as on ``/chain``), divided by the time between them. Thermal jitter averages out of the
    signed projection; a straight chain gliding at v gives exactly v.
    """

    def __init__(self) -> None:
        self._last: tuple[float, np.ndarray] | None = None
        self._along_m = 0.0
        self._bead_time_s = 0.0

    def __repr__(self) -> str:
        return "ContourSpeed()"

    def push(self, t_s: float, beads_m: np.ndarray) -> None:
        """Add the chain, shape (N, 2), m, head first, at time ``t_s`` (s)."""
        beads = np.asarray(beads_m, dtype=np.float64).reshape(-1, 2)
        if len(beads) < 2:
            self._last = None
            return
        if self._last is not None and self._last[1].shape == beads.shape \
                and t_s > self._last[0]:
            t0, before = self._last
            ahead = np.empty_like(before)  # toward the head: bead i−1 from bead i+1
            ahead[1:-1] = before[:-2] - before[2:]
            ahead[0] = before[0] - before[1]
            ahead[-1] = before[-2] - before[-1]
            norm = np.hypot(ahead[:, 0], ahead[:, 1])
            ok = norm > 0
            step = np.sum((beads - before)[ok] * ahead[ok], axis=1) / norm[ok]
            self._along_m += float(step.sum())
            self._bead_time_s += float(ok.sum()) * (t_s - t0)
        self._last = (float(t_s), beads)

    @property
    def speed_m_s(self) -> float | None:
        """v_∥ (m/s); None before two frames or for a chain that never moved forward."""
        if not self._bead_time_s > 0:
            return None
        v = self._along_m / self._bead_time_s
        return v if v > 0 else None

    def t_star_s(self, arena_diameter_m: float) -> float | None:
        """t* = D / v_∥ (s); None without a forward speed."""
        v = self.speed_m_s
        return arena_diameter_m / v if v else None
