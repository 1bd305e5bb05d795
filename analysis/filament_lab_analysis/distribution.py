"""The cluster-size distribution P(s) and its fit P(s) ∝ s^(−γ) e^(−s/s*).

P(s) is the fraction of clusters of size s (pooled over the frames of a window). The fit is
linear in (ln A, γ, 1/s*) once logarithms are taken, so it is a weighted linear least-squares
problem solved by scipy; each size is weighted by its cluster count (Poisson error of ln P).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import linalg


def size_pdf(counts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """P(s) from cluster counts indexed by size.

    Args:
        counts: ``counts[s]`` clusters of size s, shape (s_max + 1,); index 0 is ignored.

    Returns:
        ``(s, P)``: the sizes that occur and their fractions (summing to 1), shapes (k,).
    """
    counts = np.asarray(counts, dtype=np.float64)
    sizes = np.nonzero(counts[1:])[0] + 1
    total = counts[sizes].sum()
    return sizes, (counts[sizes] / total if total else counts[sizes])


def mean_size(counts: np.ndarray) -> float:
    """⟨s⟩ = Σ s P(s) from cluster counts indexed by size; NaN without clusters."""
    sizes, pdf = size_pdf(counts)
    return float(np.dot(sizes, pdf)) if len(sizes) else float("nan")


@dataclass(frozen=True)
class PowerLawCutoff:
    """Result of the P(s) ∝ s^(−γ) e^(−s/s*) fit.

    Attributes:
        gamma: Exponent γ (the paper's table lists −γ).
        gamma_err: Standard error of γ.
        inv_s_star: 1/s* (may be ≤ 0 when no cutoff is visible).
        inv_s_star_err: Standard error of 1/s*.
        log_amplitude: ln A of P(s) = A s^(−γ) e^(−s/s*).
        n_sizes: Number of distinct sizes fitted.
    """

    gamma: float
    gamma_err: float
    inv_s_star: float
    inv_s_star_err: float
    log_amplitude: float
    n_sizes: int

    @property
    def s_star(self) -> float | None:
        """Cutoff size s*, or None when the fit shows no cutoff (1/s* ≤ 0)."""
        return 1.0 / self.inv_s_star if self.inv_s_star > 0 else None

    def __call__(self, s: np.ndarray) -> np.ndarray:
        """The fitted P(s)."""
        s = np.asarray(s, dtype=np.float64)
        return np.exp(self.log_amplitude - self.gamma * np.log(s) - self.inv_s_star * s)

    def to_dict(self) -> dict[str, float | int | None]:
        """JSON-ready fields."""
        return {
            "gamma": self.gamma,
            "gamma_err": self.gamma_err,
            "s_star": self.s_star,
            "inv_s_star": self.inv_s_star,
            "inv_s_star_err": self.inv_s_star_err,
            "n_sizes": self.n_sizes,
        }


def fit_power_law_cutoff(counts: np.ndarray) -> PowerLawCutoff | None:
    """Fit P(s) ∝ s^(−γ) e^(−s/s*) to cluster counts indexed by size.

    Returns:
        The fit, or None with fewer than four distinct sizes (three parameters need a residual).
    """
    counts = np.asarray(counts, dtype=np.float64)
    sizes, pdf = size_pdf(counts)
    if len(sizes) < 4:
        return None
    weight = np.sqrt(counts[sizes])
    design = np.column_stack([np.ones(len(sizes)), -np.log(sizes), -sizes.astype(np.float64)])
    target = np.log(pdf)
    coef, _, rank, _ = linalg.lstsq(design * weight[:, None], target * weight)
    if rank < 3:
        return None
    resid = (design @ coef - target) * weight
    dof = len(sizes) - 3
    cov = linalg.inv((design * weight[:, None]).T @ (design * weight[:, None])) * (
        resid @ resid / dof
    )
    err = np.sqrt(np.diag(cov))
    return PowerLawCutoff(
        gamma=float(coef[1]),
        gamma_err=float(err[1]),
        inv_s_star=float(coef[2]),
        inv_s_star_err=float(err[2]),
        log_amplitude=float(coef[0]),
        n_sizes=len(sizes),
    )
