"""Growth of the mean cluster size: the paper's saturating exponential and Smoluchowski.

⟨s(t)⟩ = 1 + s_L (1 − e^(−k_eff t)) gives the long-time size s_L (⟨s⟩_L − 1 in the paper's
normalisation ⟨s̃⟩_L = s_L / N_t) and the rate k_eff = k_a + k_f, τ = 1/k_eff. Early times are
compared with Smoluchowski's constant-kernel solution (SI section 6):
s_n(t) = N_tot (t/τ_s)^(n−1) / (1 + t/τ_s)^(n+1), τ_s = 2 / (k N_tot), shifted by t0 ≥ 0
because a random initial state already holds some pairs.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
from scipy.optimize import OptimizeWarning, curve_fit, minimize_scalar


def saturating(t: np.ndarray, s_l: float, k_eff: float) -> np.ndarray:
    """1 + s_L (1 − e^(−k_eff t))."""
    return 1.0 + s_l * (1.0 - np.exp(-k_eff * np.asarray(t, dtype=np.float64)))


@dataclass(frozen=True)
class GrowthFit:
    """Fit of ⟨s(t)⟩ = 1 + s_L (1 − e^(−k_eff t)).

    Attributes:
        s_L: Fitted long-time size s_L (dimensionless).
        s_L_err: Its standard error.
        k_eff: Rate k_eff (1/s).
        k_eff_err: Its standard error (1/s).
    """

    s_L: float
    s_L_err: float
    k_eff: float
    k_eff_err: float

    @property
    def tau_s(self) -> float:
        """τ = 1/k_eff (s)."""
        return 1.0 / self.k_eff

    def __call__(self, t: np.ndarray) -> np.ndarray:
        """The fitted ⟨s(t)⟩."""
        return saturating(t, self.s_L, self.k_eff)


def _saturating_jacobian(t: np.ndarray, s_l: float, k_eff: float) -> np.ndarray:
    decay = np.exp(-k_eff * t)
    return np.column_stack([1.0 - decay, s_l * t * decay])


def fit_growth(t_s: np.ndarray, mean_size: np.ndarray) -> GrowthFit | None:
    """Least-squares fit of the saturating exponential to a ⟨s⟩(t) time series.

    For a given k_eff the best s_L is linear, s_L(k) = Σ y·u / Σ u² with y = ⟨s⟩ − 1 and
    u = 1 − e^(−k t), so the fit is a one-dimensional bounded minimisation over log k_eff
    (scipy's ``minimize_scalar``, "variable projection"): the same optimum as a
    two-parameter least squares, in a few ms for thousands of points, and it cannot run away.
    Standard errors come from the Jacobian at the optimum, as in ``curve_fit``.

    Args:
        t_s: Times (s), shape (n,).
        mean_size: ⟨s⟩ at those times, shape (n,); NaN entries are skipped.

    Returns:
        The fit, or None when the series is too short or flat, or has not begun to saturate:
        the best k_eff lies at the edge of the searched range (10⁻⁴ to 10⁴ per run length), or
        the standard error of s_L exceeds s_L.
    """
    t = np.asarray(t_s, dtype=np.float64)
    s = np.asarray(mean_size, dtype=np.float64)
    keep = np.isfinite(t) & np.isfinite(s)
    t, s = t[keep], s[keep]
    if len(t) < 4 or t[-1] <= t[0] or np.ptp(s) == 0:
        return None
    y = s - 1.0
    span = float(t[-1])

    def s_l_of(k: float) -> tuple[float, np.ndarray]:
        u = -np.expm1(-k * t)
        uu = float(np.dot(u, u))
        return (max(float(np.dot(y, u)) / uu, 0.0) if uu > 0 else 0.0), u

    def residual(log_k: float) -> float:
        s_l, u = s_l_of(np.exp(log_k))
        r = y - s_l * u
        return float(np.dot(r, r))

    lo, hi = np.log(1e-4 / span), np.log(1e4 / span)
    grid = np.linspace(lo, hi, 41)
    best = int(np.argmin([residual(g) for g in grid]))
    if best in (0, len(grid) - 1):
        return None
    found = minimize_scalar(residual, bounds=(grid[best - 1], grid[best + 1]), method="bounded",
                            options={"xatol": 1e-10})
    k = float(np.exp(found.x))
    s_l, _ = s_l_of(k)
    if not s_l > 0:
        return None
    jac = _saturating_jacobian(t, s_l, k)
    dof = max(len(t) - 2, 1)
    try:
        cov = np.linalg.inv(jac.T @ jac) * (found.fun / dof)
    except np.linalg.LinAlgError:
        return None
    err = np.sqrt(np.abs(np.diag(cov)))
    if not err[0] < s_l:  # not constrained: the series has not begun to saturate
        return None
    return GrowthFit(s_L=s_l, s_L_err=float(err[0]), k_eff=k, k_eff_err=float(err[1]))


def smoluchowski(t: np.ndarray, n: int, n_tot: float, tau: float, t0: float = 0.0) -> np.ndarray:
    """Number of clusters of size n at time t for the constant kernel (no fragmentation)."""
    x = (np.asarray(t, dtype=np.float64) + t0) / tau
    return n_tot * (x / (1 + x)) ** (n - 1) / (1 + x) ** 2


@dataclass(frozen=True)
class SmoluchowskiFit:
    """Constant-kernel fit of the counts of clusters of sizes 1…4 at early times.

    Attributes:
        n_tot: N_tot, the initial number of clusters of the fitted solution.
        tau_s: τ_s = 2 / (k N_tot) (s).
        t0_s: Time shift (s) at which the solution matches the first frame.
        k: Kernel constant k (1/s per cluster).
        t_max_s: Latest time used in the fit (s).
        tau_err_s: Standard error of τ_s (s).
    """

    n_tot: float
    tau_s: float
    t0_s: float
    k: float
    t_max_s: float
    tau_err_s: float

    def counts(self, t: np.ndarray, n: int) -> np.ndarray:
        """The fitted s_n(t)."""
        return smoluchowski(t, n, self.n_tot, self.tau_s, self.t0_s)


def fit_smoluchowski(
    t_s: np.ndarray, counts_1to4: np.ndarray, *, t_max_s: float | None = None
) -> SmoluchowskiFit | None:
    """Fit s_1…s_4 jointly with the constant-kernel solution (Poisson weights).

    Args:
        t_s: Times (s), shape (n,).
        counts_1to4: Number of clusters of sizes 1…4 at those times, shape (n, 4).
        t_max_s: Use only t ≤ t_max_s (early times); all when None.

    Returns:
        The fit, or None with fewer than five frames or no convergence.
    """
    t = np.asarray(t_s, dtype=np.float64)
    c = np.asarray(counts_1to4, dtype=np.float64).reshape(-1, 4)
    if t_max_s is not None:
        keep = t <= t_max_s
        t, c = t[keep], c[keep]
    if len(t) < 5 or c[0, 0] <= 0 or t[-1] <= t[0]:
        return None
    t = t - t[0]
    sizes = np.repeat(np.arange(1, 5)[None, :], len(t), axis=0).ravel()
    times = np.repeat(t, 4)

    def model(_x: np.ndarray, n_tot: float, tau: float, t0: float) -> np.ndarray:
        x = (times + t0) / tau
        return n_tot * (x / (1 + x)) ** (sizes - 1) / (1 + x) ** 2

    n0 = c[0].sum() + c[0, 1:].sum()
    x0 = max(c[0, 1] / max(c[0, 0], 1.0), 1e-3)
    drop = np.nonzero(c[:, 0] <= c[0, 0] / 2)[0]
    tau0 = t[drop[0]] if len(drop) and t[drop[0]] > 0 else t[-1]
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", (OptimizeWarning, RuntimeWarning))
            popt, pcov = curve_fit(
                model, times, c.ravel(), p0=(n0, tau0, x0 * tau0),
                sigma=np.sqrt(np.maximum(c.ravel(), 1.0)),
                bounds=([0, 1e-12, 0], [np.inf, np.inf, np.inf]), maxfev=20000,
            )
    except (RuntimeError, ValueError):
        return None
    n_tot, tau, t0 = (float(v) for v in popt)
    return SmoluchowskiFit(n_tot=n_tot, tau_s=tau, t0_s=t0, k=2.0 / (tau * n_tot),
                           t_max_s=float(t[-1]), tau_err_s=float(np.sqrt(pcov[1, 1])))
