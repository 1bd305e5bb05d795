"""Filament conformation: tangent–tangent correlation along the contour and ℓ_p.

Pinned convention (design): ⟨t̂(u)·t̂(u+s)⟩ = exp(−s/ℓ_p), averaged over u and frames, 2D, no
factor 2. In the κ/kT convention of a 2D worm-like chain the same curve reads
exp(−s/(2ℓ_p^κ)), so ``lp_kappa_m = ℓ_p / 2`` is reported beside it under its own name.
"""

from __future__ import annotations

from collections import deque

import numba
import numpy as np
from scipy.optimize import minimize_scalar

#: ℓ_p's goodness-of-fit rule (:attr:`TangentCorrelation.lp_withheld`): the largest rms miss of
#: the exponential over the fitted lags, and the highest C(s) after C has reached 0.
MAX_FIT_RMS = 0.1
MAX_RETURN = 0.2


@numba.njit(cache=True)
def _accumulate(beads: np.ndarray, sums: np.ndarray, counts: np.ndarray) -> float:
    """Add one frame's ⟨t̂_i·t̂_{i+k}⟩ sums per lag k; return the summed bond length."""
    m = beads.shape[0] - 1
    tx = np.empty(m)
    ty = np.empty(m)
    total = 0.0
    for i in range(m):
        dx = beads[i + 1, 0] - beads[i, 0]
        dy = beads[i + 1, 1] - beads[i, 1]
        length = np.sqrt(dx * dx + dy * dy)
        total += length
        tx[i] = dx / length if length > 0 else 0.0
        ty[i] = dy / length if length > 0 else 0.0
    for k in range(min(m, sums.shape[0])):
        acc = 0.0
        for i in range(m - k):
            acc += tx[i] * tx[i + k] + ty[i] * ty[i + k]
        sums[k] += acc
        counts[k] += m - k
    return total


def fit_decay_length(s: np.ndarray, c: np.ndarray, *, guess: float) -> float | None:
    """Least-squares ℓ in c(s) = exp(−s/ℓ): a bounded one-dimensional search over log ℓ
    (scipy's ``minimize_scalar``) within 10⁻³…10³ × ``guess``; the same optimum as
    ``curve_fit`` (tested) at a tenth of its cost. None if the best ℓ lies at the edge."""

    def residual(log_l: float) -> float:
        r = c - np.exp(-s / np.exp(log_l))
        return float(np.dot(r, r))

    if not (np.isfinite(guess) and guess > 0):
        return None
    lo, hi = np.log(1e-3 * guess), np.log(1e3 * guess)
    found = minimize_scalar(residual, bounds=(lo, hi), method="bounded",
                            options={"xatol": 1e-10})
    if not found.success or found.x - lo < 1e-6 or hi - found.x < 1e-6:
        return None
    return float(np.exp(found.x))


class TangentCorrelation:
    """Running ⟨t̂(u)·t̂(u+s)⟩ over frames and the fitted decay length ℓ_p.

    Args:
        n_beads: Beads per chain N (lags 0…N−2).
        window_frames: Average over the latest this many frames only (a rolling window for
            live use); None averages over every frame pushed.
    """

    def __init__(self, n_beads: int, *, window_frames: int | None = None) -> None:
        self.n_beads = int(n_beads)
        self.window_frames = window_frames
        lags = max(self.n_beads - 1, 1)
        self._sums = np.zeros(lags)
        self._counts = np.zeros(lags, dtype=np.int64)
        self._bond_sum = 0.0
        self._bonds = 0
        self._recent: deque[tuple[np.ndarray, np.ndarray, float, int]] = deque()
        self.n_frames = 0

    def __repr__(self) -> str:
        return f"TangentCorrelation(n_beads={self.n_beads!r}, window_frames={self.window_frames!r})"

    def push(self, beads_m: np.ndarray) -> None:
        """Add one chain conformation, shape (N, 2), m (head first; order does not matter)."""
        if len(beads_m) < 2:
            return
        if self.window_frames is None:
            self._bond_sum += _accumulate(beads_m, self._sums, self._counts)
            self._bonds += len(beads_m) - 1
        else:
            sums, counts = np.zeros_like(self._sums), np.zeros_like(self._counts)
            frame = (sums, counts, _accumulate(beads_m, sums, counts), len(beads_m) - 1)
            self._add(frame, +1)
            self._recent.append(frame)
            if len(self._recent) > self.window_frames:
                self._add(self._recent.popleft(), -1)
        self.n_frames += 1

    def _add(self, frame: tuple[np.ndarray, np.ndarray, float, int], sign: int) -> None:
        sums, counts, bond_sum, bonds = frame
        self._sums += sign * sums
        self._counts += sign * counts
        self._bond_sum += sign * bond_sum
        self._bonds += sign * bonds

    def compute(self, beads_m: np.ndarray) -> TangentCorrelation:
        """Accumulate frames, shape (n_frames, N, 2) or (N, 2); returns ``self``."""
        beads = np.asarray(beads_m, dtype=np.float64)
        for frame in beads.reshape(-1, beads.shape[-2], 2):
            self.push(frame)
        return self

    @property
    def bond_length_m(self) -> float:
        """Mean bond length b (m); NaN before any frame."""
        return self._bond_sum / self._bonds if self._bonds else float("nan")

    @property
    def s_m(self) -> np.ndarray:
        """Contour separations s = k·b of the lags with data, shape (n_lags,), m."""
        return np.nonzero(self._counts)[0] * self.bond_length_m

    @property
    def correlation(self) -> np.ndarray:
        """⟨t̂(u)·t̂(u+s)⟩ at :attr:`s_m`, shape (n_lags,), dimensionless."""
        keep = self._counts > 0
        return self._sums[keep] / self._counts[keep]

    @property
    def lp_m(self) -> float | None:
        """Decay length ℓ_p of the correlation (m); None if it does not decay (a rigid rod) or
        is not an exponential decay (:attr:`lp_withheld`)."""
        return self._fit()[0]

    @property
    def lp_withheld(self) -> str | None:
        """Why ℓ_p is None although the correlation decays; None when ℓ_p is given or C(s)
        simply does not decay.

        The goodness-of-fit rule (docs/analysis.md, ℓ_p): exp(−s/ℓ_p) is fitted over the lags
        before C first reaches 0. ℓ_p is withheld when that fit misses C by more than
        :data:`MAX_FIT_RMS` (root mean square), or when C, after reaching 0, comes back above
        :data:`MAX_RETURN`: a correlation that swings back up describes one coiled or
        periodic shape held over the frames, not a decay with a length.
        """
        return self._fit()[1]

    def _fit(self) -> tuple[float | None, str | None]:
        s, c = self.s_m, self.correlation
        if len(s) < 2:
            return None, None
        zero = np.nonzero(c <= 0)[0]
        end = zero[0] if len(zero) else len(c)
        fs, fc = s[:end], c[:end]
        if len(fs) < 2 or fc[-1] >= 1.0 - 1e-9:
            return None, None
        lp = fit_decay_length(fs, fc, guess=-fs[-1] / np.log(fc[-1]))
        if lp is None:
            return None, None
        rms = float(np.sqrt(np.mean((fc - np.exp(-fs / lp)) ** 2)))
        if rms > MAX_FIT_RMS:
            return None, (f"exp(−s/ℓ_p) misses the tangent correlation by {rms:.2f} rms over "
                          f"its first {end} lags (more than {MAX_FIT_RMS})")
        back = float(c[end:].max()) if end < len(c) else 0.0
        if back > MAX_RETURN:
            return None, (f"the tangent correlation crosses 0 at s = {s[end]:.3g} m and comes "
                          f"back to {back:.2f} (above {MAX_RETURN}): a held coil or wave, "
                          "not an exponential decay")
        return lp, None

    @property
    def lp_kappa_m(self) -> float | None:
        """ℓ_p in the κ/kT convention of a 2D worm-like chain, ℓ_p / 2 (m)."""
        lp = self.lp_m
        return None if lp is None else lp / 2
