"""Growth of the mean cluster size: the paper's saturating exponential and Smoluchowski.

⟨s(t)⟩ = 1 + s_L (1 − e^(−k_eff t)) gives the long-time size s_L (⟨s⟩_L − 1 in the paper's
normalisation ⟨s̃⟩_L = s_L / N_t) and the rate k_eff = k_a + k_f, τ = 1/k_eff. The start is fitted
too (s_0 for the 1), and a fit counts only when the series has saturated: a series that is still
rising gives a lower bound, not a plateau. Early times are
compared with Smoluchowski's constant-kernel solution (SI section 6):
s_n(t) = N_tot (t/τ_s)^(n−1) / (1 + t/τ_s)^(n+1), τ_s = 2 / (k N_tot), shifted by t0 ≥ 0
because a random initial state already holds some pairs.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np
from scipy.optimize import OptimizeWarning, curve_fit, minimize_scalar


def saturating(t: np.ndarray, s_l: float, k_eff: float, s_0: float = 1.0) -> np.ndarray:
    """s_0 + (1 + s_L − s_0)(1 − e^(−k_eff t)): 1 + s_L (1 − e^(−k_eff t)) when s_0 = 1."""
    rise = 1.0 + s_l - s_0
    return s_0 + rise * -np.expm1(-k_eff * np.asarray(t, dtype=np.float64))


#: Saturation criterion (docs/analysis.md): the run covers at least this many 1/k_eff …
MIN_K_T = 3.0
#: … the relative standard errors of s_L and of k_eff are at most this …
MAX_REL_ERR = 0.25
#: … and over the last third of the run ⟨s⟩ rises by at most this fraction of the fitted rise
#: (plus two standard errors of that late rise).
MAX_LATE_RISE = 0.10


@dataclass(frozen=True)
class GrowthFit:
    """Fit of ⟨s(t)⟩ = s_0 + (1 + s_L − s_0)(1 − e^(−k_eff t)) and its saturation verdict.

    s_L keeps the paper's meaning, ⟨s⟩_L − 1 with ⟨s⟩_L the long-time size; s_0 is the fitted
    size at the first frame (a random initial state already holds pairs, ⟨s(0)⟩ ≈ 1.02–1.04).
    With s_0 = 1 this is the design's 1 + s_L (1 − e^(−k_eff t)).

    Attributes:
        s_L: Long-time size minus one (dimensionless).
        s_L_err: Its standard error.
        k_eff: Rate k_eff (1/s).
        k_eff_err: Its standard error (1/s).
        s_0: Fitted ⟨s⟩ at the first frame.
        k_T: k_eff times the fitted span of the run: how many relaxation times it covers.
        late_rise: Rise of ⟨s⟩ over the last third of the run from a straight-line fit to it,
            as a fraction of the fitted rise 1 + s_L − s_0.
        saturated: Whether the series shows saturation (docs/analysis.md); only then are s_L
            and k_eff the run's plateau and rate rather than a lower bound and a guess.
        reason: Why it is not saturated, one line; None when saturated.
    """

    s_L: float
    s_L_err: float
    k_eff: float
    k_eff_err: float
    s_0: float = 1.0
    k_T: float = float("inf")
    late_rise: float = 0.0
    saturated: bool = True
    reason: str | None = None

    @property
    def tau_s(self) -> float:
        """τ = 1/k_eff (s)."""
        return 1.0 / self.k_eff

    def __call__(self, t: np.ndarray) -> np.ndarray:
        """The fitted ⟨s(t)⟩, t in s since the first frame."""
        return saturating(t, self.s_L, self.k_eff, self.s_0)

    def to_dict(self) -> dict[str, float | bool | str | None]:
        """Every field, for summary.json's ``growth`` and /analysis/summary."""
        return {"saturated": self.saturated, "reason": self.reason, "s_L": self.s_L,
                "s_L_err": self.s_L_err, "k_eff": self.k_eff, "k_eff_err": self.k_eff_err,
                "s_0": self.s_0, "k_T": self.k_T, "late_rise": self.late_rise}


def plateau(fit: GrowthFit | None) -> GrowthFit | None:
    """The fit when it is the run's plateau (saturated), else None: what s_L, k_eff and their
    scaled forms are reported from, offline and live."""
    return fit if fit is not None and fit.saturated else None


def _in_time_order(t: np.ndarray) -> bool:
    """At least five times, never decreasing, and spanning a positive interval."""
    return len(t) >= 5 and bool(np.all(np.diff(t) >= 0)) and t[-1] > t[0]


def _verdict(k_t: float, s_l: float, s_l_err: float, late: float, late_err: float,
             rise: float, *, k_eff: float, k_eff_err: float) -> str | None:
    """Why a fit is not the run's plateau (docs/analysis.md), one line; None when it is."""
    if k_t < MIN_K_T:
        shown = math.floor(k_t * 100) / 100 if k_t >= 1 else float(f"{k_t:.2g}")  # never "3 of 3"
        return f"the run covers {shown:g} of the {MIN_K_T:g} relaxation times 1/k_eff needed"
    if not (s_l > 0 and s_l_err <= MAX_REL_ERR * s_l):
        return f"s_L = {s_l:.3g} ± {s_l_err:.2g} is not determined to {MAX_REL_ERR:.0%}"
    if not k_eff_err <= MAX_REL_ERR * k_eff:
        return (f"k_eff = {k_eff:.3g} ± {k_eff_err:.2g} /s is not determined to "
                f"{MAX_REL_ERR:.0%} (a rise faster than the frames resolve?)")
    if late > MAX_LATE_RISE * rise + 2 * late_err:
        return (f"⟨s⟩ still rises by {late / rise:.0%} of the fitted rise over the last third "
                "of the run")
    return None


def _late_rise(t: np.ndarray, s: np.ndarray) -> tuple[float, float]:
    """Rise of a straight line fitted to the last third of the run, over that third, and its
    standard error."""
    late = t >= t[0] + (t[-1] - t[0]) * 2.0 / 3.0
    tl, sl = t[late], s[late]
    if len(tl) < 3 or np.ptp(tl) == 0:
        return 0.0, np.inf
    x = tl - tl.mean()
    sxx = float(np.dot(x, x))
    slope = float(np.dot(x, sl - sl.mean())) / sxx
    resid = sl - sl.mean() - slope * x
    se = np.sqrt(float(np.dot(resid, resid)) / max(len(tl) - 2, 1) / sxx)
    span = float(np.ptp(tl))
    return slope * span, float(se * span)


def _series(t_s: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """The finite points of a series, its times from the first; None when there is nothing to
    fit (fewer than five, out of order, all at one time, or flat)."""
    t = np.asarray(t_s, dtype=np.float64)
    v = np.asarray(y, dtype=np.float64)
    keep = np.isfinite(t) & np.isfinite(v)
    t, v = t[keep], v[keep]
    if not _in_time_order(t) or np.ptp(v) == 0:
        return None
    return t - t[0], v


def _relaxation(t: np.ndarray, y: np.ndarray, start: float | None
                ) -> tuple[float, float, float, np.ndarray, float] | None:
    """y(t) = y_0 + Δ (1 − e^(−k t)) by variable projection: for a given k the model is linear
    in y_0 and Δ (or in Δ alone when ``start`` fixes y_0), so the fit is a bounded
    one-dimensional minimisation over log k. Returns y_0, Δ, k, the parameters' covariance
    (y_0, Δ, k; y_0's row and column zero when fixed) and the residual sum of squares; None at
    the edge of the searched k range (10⁻⁴ to 10⁴ per run length) or for a singular Jacobian."""
    span = float(t[-1])

    def linear(k: float) -> tuple[np.ndarray, np.ndarray]:
        u = -np.expm1(-k * t)
        if start is None:
            design = np.column_stack([np.ones_like(t), u])
            coef, *_ = np.linalg.lstsq(design, y, rcond=None)
            return coef, y - design @ coef
        rise = float(np.dot(u, y - start) / np.dot(u, u)) if np.dot(u, u) > 0 else 0.0
        return np.array([start, rise]), y - start - rise * u

    def residual(log_k: float) -> float:
        _, r = linear(np.exp(log_k))
        return float(np.dot(r, r))

    lo, hi = np.log(1e-4 / span), np.log(1e4 / span)
    grid = np.linspace(lo, hi, 41)
    best = int(np.argmin([residual(g) for g in grid]))
    if best in (0, len(grid) - 1):
        return None
    found = minimize_scalar(residual, bounds=(grid[best - 1], grid[best + 1]), method="bounded",
                            options={"xatol": 1e-10})
    k = float(np.exp(found.x))
    (y_0, rise), _ = linear(k)
    decay = np.exp(-k * t)
    columns = [1.0 - decay, rise * t * decay]
    if start is None:
        columns.insert(0, np.ones_like(t))
    jac = np.column_stack(columns)
    dof = max(len(t) - jac.shape[1], 1)
    try:
        cov = np.linalg.inv(jac.T @ jac) * (found.fun / dof)
    except np.linalg.LinAlgError:
        return None
    if start is not None:
        cov = np.pad(cov, ((1, 0), (1, 0)))
    return float(y_0), float(rise), k, cov, float(found.fun)


def fit_growth(t_s: np.ndarray, mean_size: np.ndarray, *,
               start: float | None = None, min_tau_s: float | None = None) -> GrowthFit | None:
    """Least-squares fit of the saturating exponential to a ⟨s⟩(t) time series.

    For a given k_eff the model is linear in s_0 and the rise, so the fit is a one-dimensional
    bounded minimisation over log k_eff (scipy's ``minimize_scalar``, "variable projection"):
    the same optimum as a three-parameter least squares, in a few ms for thousands of points,
    and it cannot run away. Standard errors come from the Jacobian at the optimum, as in
    ``curve_fit``. The fit is then judged (docs/analysis.md): it is ``saturated`` only when
    k_eff·T ≥ 3, s_L_err ≤ s_L/4, k_eff_err ≤ k_eff/4, and the last third of the series rises
    by at most a tenth of the fitted rise (beyond two standard errors).

    Args:
        t_s: Times (s), shape (n,).
        mean_size: ⟨s⟩ at those times, shape (n,); NaN entries are skipped.
        start: None fits s_0 (the default); 1.0 forces Eq. 1 through ⟨s(0)⟩ = 1, the paper's
            literal form (.tex line 142).
        min_tau_s: The run's t* (s), when known: a fit that relaxes faster than one passage
            (1/k_eff < t*) is not saturated. The aggregation–fragmentation plateau takes many
            passages (τ/t* ≈ 35, .tex line 149); a relaxation within one is the start-up (the
            first pairs of a random layout), and a flat series after it looks saturated.

    Returns:
        The fit, or None when there is nothing to fit: fewer than five points, times out of
        order or all equal, a flat series, a series that falls, or a best k_eff at the edge of
        the searched range (10⁻⁴ to 10⁴ per run length).
    """
    series = _series(t_s, mean_size)
    if series is None:
        return None
    t, s = series
    found = _relaxation(t, s, start)
    if found is None:
        return None
    s_0, rise, k, cov, _ = found
    if not rise > 0:
        return None
    s_l = float(s_0 + rise - 1.0)
    s_l_err = float(np.sqrt(abs(cov[0, 0] + cov[1, 1] + 2 * cov[0, 1])))
    k_err = float(np.sqrt(abs(cov[2, 2])))
    k_t = k * float(t[-1])
    late, late_err = _late_rise(t, s)
    reason = _verdict(k_t, s_l, s_l_err, late, late_err, rise, k_eff=k, k_eff_err=k_err)
    if reason is None and min_tau_s and 1.0 / k < min_tau_s:
        reason = (f"⟨s⟩(t) relaxes in 1/k_eff = {1 / k:.3g} s, within one passage (t* = "
                  f"{min_tau_s:.3g} s): a start-up transient, not the plateau, which takes "
                  "many passages")
    return GrowthFit(s_L=s_l, s_L_err=s_l_err, k_eff=k, k_eff_err=k_err, s_0=float(s_0),
                     k_T=float(k_t), late_rise=float(late / rise), saturated=reason is None,
                     reason=reason)


@dataclass(frozen=True)
class DecayFit:
    """Fit of the number of clusters N_c(t) = N_∞ + (N_0 − N_∞) e^(−k t).

    Attributes:
        n_start: N_0, the fitted count at the first frame.
        n_end: N_∞, the fitted long-time count.
        k: The rate (1/s); τ = 1/k.
        k_err: Its standard error (1/s).
        k_T: k times the run's span: the relaxation times the run covers.
    """

    n_start: float
    n_end: float
    k: float
    k_err: float
    k_T: float

    @property
    def tau_s(self) -> float:
        """τ = 1/k (s): the time N_c takes for 63 % of its drop."""
        return 1.0 / self.k


def fit_cluster_decay(t_s: np.ndarray, n_clusters: np.ndarray) -> DecayFit | None:
    """Least-squares fit of N_c(t) = N_∞ + (N_0 − N_∞) e^(−k t): the relaxation of the number
    of clusters, the τ reading that ⟨s⟩ = N_t / N_c turns into an S-shaped rise.

    Returns:
        The fit, or None with fewer than five points, a count that does not fall, or a best k
        at the edge of the searched range.
    """
    series = _series(t_s, n_clusters)
    if series is None:
        return None
    t, n = series
    found = _relaxation(t, n, None)
    if found is None or not found[1] < 0:
        return None
    n_0, drop, k, cov, _ = found
    return DecayFit(n_start=n_0, n_end=n_0 + drop, k=k, k_err=float(np.sqrt(abs(cov[2, 2]))),
                    k_T=k * float(t[-1]))


def observed_level(t_s: np.ndarray, mean_size: np.ndarray) -> float | None:
    """⟨s⟩ − 1 averaged over the last tenth of the run: the level a run has reached, the only
    honest "≥" for a run that has not saturated (no extrapolation); None without two frames."""
    t = np.asarray(t_s, dtype=np.float64)
    s = np.asarray(mean_size, dtype=np.float64)
    keep = np.isfinite(t) & np.isfinite(s)
    t, s = t[keep], s[keep]
    if len(t) < 2 or not t[-1] > t[0]:
        return None
    return float(np.mean(s[t >= t[-1] - 0.1 * (t[-1] - t[0])]) - 1.0)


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


def _smoluchowski_start(t: np.ndarray, c: np.ndarray) -> tuple[float, float, float]:
    """Starting point (N_tot, τ_s, t0) of the fit, from the counts c (n, 4) at times t since
    the first frame: N_tot ≈ s_1 + 2 s_2 + 2 s_3 + 2 s_4 at the first frame (one cluster per
    monomer to first order); τ_s ≈ the time the singles take to halve (s_1 ∝ 1/(1 + t/τ)² halves
    at 0.41 τ; the whole run if they never do); t0 ≈ τ_s s_2/s_1 at the first frame (s_2/s_1 =
    x/(1 + x) ≈ t0/τ), at least 10⁻³ τ_s."""
    n0 = c[0].sum() + c[0, 1:].sum()
    x0 = max(c[0, 1] / max(c[0, 0], 1.0), 1e-3)
    drop = np.nonzero(c[:, 0] <= c[0, 0] / 2)[0]
    tau0 = t[drop[0]] if len(drop) and t[drop[0]] > 0 else t[-1]
    return float(n0), float(tau0), float(x0 * tau0)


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
    if not _in_time_order(t) or c[0, 0] <= 0:
        return None
    t = t - t[0]
    sizes = np.repeat(np.arange(1, 5)[None, :], len(t), axis=0).ravel()
    times = np.repeat(t, 4)

    def model(_x: np.ndarray, n_tot: float, tau: float, t0: float) -> np.ndarray:
        x = (times + t0) / tau
        return n_tot * (x / (1 + x)) ** (sizes - 1) / (1 + x) ** 2

    n0, tau0, t00 = _smoluchowski_start(t, c)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", (OptimizeWarning, RuntimeWarning))
            popt, pcov = curve_fit(
                model, times, c.ravel(), p0=(n0, tau0, t00),
                sigma=np.sqrt(np.maximum(c.ravel(), 1.0)),
                bounds=([0, 1e-12, 0], [np.inf, np.inf, np.inf]), maxfev=20000,
            )
    except (RuntimeError, ValueError):
        return None
    n_tot, tau, t0 = (float(v) for v in popt)
    return SmoluchowskiFit(n_tot=n_tot, tau_s=tau, t0_s=t0, k=2.0 / (tau * n_tot),
                           t_max_s=float(t[-1]), tau_err_s=float(np.sqrt(pcov[1, 1])))
