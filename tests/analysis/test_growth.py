import numpy as np
import pytest
from analysis.growth import fit_growth, fit_smoluchowski, saturating, smoluchowski


def test_exact_formula():
    assert saturating(np.array([0.0]), 4.0, 1.0)[0] == 1.0
    assert saturating(np.array([np.log(2)]), 4.0, 1.0)[0] == pytest.approx(3.0)
    # Smoluchowski conserves mass: Σ n s_n = N_tot for all t.
    n = np.arange(1, 4000)
    for t in (0.0, 0.5, 3.0):
        assert (n * smoluchowski(t, n, 100.0, 1.0)).sum() == pytest.approx(100.0, rel=1e-6)


def test_growth_fit_with_noise():
    rng = np.random.default_rng(3)
    t = np.linspace(0, 300, 600)
    s = saturating(t, 7.5, 0.03) + rng.normal(0, 0.3, t.size)
    fit = fit_growth(t, s)
    assert fit.s_L == pytest.approx(7.5, abs=4 * fit.s_L_err)
    assert fit.k_eff == pytest.approx(0.03, abs=4 * fit.k_eff_err)
    assert 0 < fit.s_L_err < 0.1 and fit.tau_s == pytest.approx(1 / fit.k_eff)


def test_flat_or_short_series_has_no_fit():
    assert fit_growth(np.arange(10.0), np.full(10, 2.0)) is None
    assert fit_growth(np.arange(3.0), np.array([1.0, 2.0, 3.0])) is None


def test_smoluchowski_fit_recovers_tau():
    t = np.linspace(0, 4, 60)
    counts = np.column_stack([smoluchowski(t, n, 600.0, 2.0, 0.3) for n in range(1, 5)])
    exact = fit_smoluchowski(t, counts)
    assert (exact.n_tot, exact.tau_s, exact.t0_s) == pytest.approx((600.0, 2.0, 0.3), rel=1e-6)
    assert exact.k == pytest.approx(2 / (2.0 * 600.0), rel=1e-6)
    # Poisson counts: N_tot and t0 trade off (measured spread ±4 % over seeds), τ is sharp.
    noisy = np.random.default_rng(5).poisson(counts).astype(float)
    fit = fit_smoluchowski(t, noisy)
    assert fit.tau_s == pytest.approx(2.0, rel=0.05)
    assert fit.n_tot == pytest.approx(600.0, rel=0.08)
    assert fit_smoluchowski(t[:3], noisy[:3]) is None


@pytest.mark.parametrize("seed", range(4))
def test_growth_fit_equals_scipy_curve_fit(seed):
    """The one-dimensional (variable projection) fit reaches curve_fit's optimum and errors."""
    from scipy.optimize import curve_fit

    rng = np.random.default_rng(seed)
    t = np.linspace(0, 500, 2000)
    s = saturating(t, 3.0 + seed, 0.004 * (seed + 1)) + rng.normal(0, 0.2, t.size)
    fit = fit_growth(t, s)
    popt, pcov = curve_fit(saturating, t, s, p0=(2.0, 0.01))
    assert (fit.s_L, fit.k_eff) == pytest.approx(tuple(popt), rel=1e-6)
    assert (fit.s_L_err, fit.k_eff_err) == pytest.approx(tuple(np.sqrt(np.diag(pcov))),
                                                         rel=1e-3)


def test_a_series_that_has_not_begun_to_saturate_has_no_fit():
    rng = np.random.default_rng(1)
    t = np.linspace(0, 2000, 4096)
    assert fit_growth(t, 1 + 5e-4 * t + rng.normal(0, 0.02, t.size)) is None
