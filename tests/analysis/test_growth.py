import numpy as np
import pytest
from filament_lab_analysis.growth import fit_growth, fit_smoluchowski, saturating, smoluchowski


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
    """The one-dimensional (variable projection) fit reaches curve_fit's three-parameter
    optimum (s_L, k_eff, s_0) and its errors."""
    from scipy.optimize import curve_fit

    rng = np.random.default_rng(seed)
    t = np.linspace(0, 500, 2000)
    s = saturating(t, 3.0 + seed, 0.01 * (seed + 1), 1.03) + rng.normal(0, 0.2, t.size)
    fit = fit_growth(t, s)
    popt, pcov = curve_fit(saturating, t, s, p0=(2.0, 0.02, 1.0))
    assert (fit.s_L, fit.k_eff, fit.s_0) == pytest.approx(tuple(popt), rel=1e-6)
    assert (fit.s_L_err, fit.k_eff_err) == pytest.approx(tuple(np.sqrt(np.diag(pcov))[:2]),
                                                         rel=1e-3)
    assert fit.saturated and fit.reason is None


T = np.linspace(0, 100, 400)
NOISE = np.random.default_rng(1).normal(0, 0.05, T.size)


def test_a_random_start_above_one_does_not_bias_the_fit():
    """The initial state holds pairs (⟨s(0)⟩ ≈ 1.04): the fitted start takes that, and k_eff
    and s_L come out right. A fit forced through 1 bends to reach 1 at t = 0 and misses k_eff
    by more than 10 of its own standard errors."""
    s = 1.04 + 0.6 * -np.expm1(-T / 60) + NOISE / 5
    fit = fit_growth(T, s)
    assert fit.s_0 == pytest.approx(1.04, abs=0.01)
    assert fit.s_L == pytest.approx(0.64, abs=3 * fit.s_L_err)
    assert fit.k_eff == pytest.approx(1 / 60, abs=3 * fit.k_eff_err)
    assert not fit.saturated  # 1.7 relaxation times
    from scipy.optimize import curve_fit
    forced, cov = curve_fit(saturating, T, s, p0=(0.5, 0.1))
    assert abs(forced[1] - 1 / 60) > 10 * np.sqrt(cov[1, 1])


@pytest.mark.parametrize(("name", "series", "reason"), [
    ("exponential, 2 relaxation times", 1.03 + 7.5 * -np.expm1(-0.02 * T), "relaxation times"),
    ("exponential, half a relaxation time", 1.03 + 7.5 * -np.expm1(-0.005 * T),
     "relaxation times"),
    ("a quick rise, then a steady climb", 1.03 + 5 * -np.expm1(-T / 8) + 0.02 * T, "still rises"),
    ("S-shaped, levelling off late", 1.03 + 5 / (1 + np.exp(-(T - 30) / 6)), "relaxation times"),
])
def test_an_unsaturated_series_is_not_a_plateau(name, series, reason):
    """docs/analysis.md's criterion: each series is fitted (a lower bound, with its error) but
    not saturated, with the reason named."""
    fit = fit_growth(T, series + NOISE)
    assert fit is not None and not fit.saturated, name
    assert reason in fit.reason, fit.reason
    assert fit.s_L_err > 0


@pytest.mark.parametrize("series", [
    1.03 + 0.01 * T,  # a straight climb
    1.03 + 5 / (1 + np.exp(-(T - 90) / 10)),  # S-shaped, cut off mid-rise
    1.03 + 0.02 * T ** 2 / 100,  # accelerating
])
def test_a_series_with_no_saturating_shape_has_no_fit(series):
    fit = fit_growth(T, series + NOISE)
    assert fit is None or not fit.saturated


@pytest.mark.parametrize("k", [0.035, 0.08, 0.3])
def test_a_saturated_series_is_a_plateau(k):
    """Three or more relaxation times, flat at the end: saturated, s_L and k_eff recovered."""
    fit = fit_growth(T, saturating(T, 6.5, k, 1.03) + NOISE)
    assert fit.saturated, fit.reason
    assert fit.s_L == pytest.approx(6.5, abs=4 * fit.s_L_err)
    assert fit.k_eff == pytest.approx(k, abs=4 * fit.k_eff_err)


def test_a_series_that_has_not_begun_to_saturate_has_no_fit():
    rng = np.random.default_rng(1)
    t = np.linspace(0, 2000, 4096)
    fit = fit_growth(t, 1 + 5e-4 * t + rng.normal(0, 0.02, t.size))
    assert fit is None or not fit.saturated


def test_late_rise_of_a_hand_series():
    """The late-rise check by hand: a series flat at 2 until two thirds of the run, then a
    straight line of slope 0.03 over the last third (t = 20…30 s): a rise of exactly 0.3 with
    zero standard error; its standard error on noise equals numpy.polyfit's."""
    from filament_lab_analysis.growth import _late_rise

    t = np.linspace(0, 30, 31)
    s = np.where(t < 20, 2.0, 2.0 + 0.03 * (t - 20))
    rise, err = _late_rise(t, s)
    assert rise == pytest.approx(0.3, rel=1e-12) and err == pytest.approx(0.0, abs=1e-12)
    noisy = s + np.random.default_rng(0).normal(0, 0.05, t.size)
    rise, err = _late_rise(t, noisy)
    late = t >= 20
    (slope, _), cov = np.polyfit(t[late], noisy[late], 1, cov="unscaled")
    resid = noisy[late] - np.polyval((slope, _), t[late])
    sigma2 = resid @ resid / (late.sum() - 2)
    assert rise == pytest.approx(slope * 10, rel=1e-9)
    assert err == pytest.approx(np.sqrt(cov[0, 0] * sigma2) * 10, rel=1e-9)
    assert _late_rise(np.array([0.0, 1, 2, 3]), np.ones(4)) == (0.0, np.inf)  # 2 late points


def test_the_record_and_the_defaults():
    fit = fit_growth(T, saturating(T, 6.5, 0.08, 1.03) + NOISE)
    record = fit.to_dict()
    assert set(record) == {"saturated", "reason", "s_L", "s_L_err", "k_eff", "k_eff_err", "s_0",
                           "k_T", "late_rise"}
    assert record == {"saturated": fit.saturated, "reason": fit.reason, "s_L": fit.s_L,
                      "s_L_err": fit.s_L_err, "k_eff": fit.k_eff, "k_eff_err": fit.k_eff_err,
                      "s_0": fit.s_0, "k_T": fit.k_T, "late_rise": fit.late_rise}
    assert fit.k_T == pytest.approx(fit.k_eff * 100.0)
    assert fit(np.array([0.0]))[0] == pytest.approx(fit.s_0)
    from filament_lab_analysis.growth import GrowthFit
    plain = GrowthFit(s_L=2.0, s_L_err=0.1, k_eff=0.5, k_eff_err=0.01)  # the design's form
    assert (plain.s_0, plain.saturated, plain.reason, plain.late_rise) == (1.0, True, None, 0.0)
    assert plain.k_T == float("inf")
    assert plain(np.array([0.0, np.log(2) / 0.5])) == pytest.approx([1.0, 2.0])
    with pytest.raises(AttributeError):
        plain.s_L = 3.0  # frozen


def test_an_undetermined_plateau_is_not_saturated():
    """Five relaxation times but noise ten times the rise: s_L is fitted but not determined to
    25 %, so it is not a plateau."""
    rng = np.random.default_rng(4)
    t = np.linspace(0, 100, 60)
    fit = fit_growth(t, saturating(t, 0.3, 0.05, 1.0) + rng.normal(0, 0.3, t.size))
    assert fit is not None and not fit.saturated
    assert "is not determined to 25%" in fit.reason


def test_nan_entries_are_skipped():
    s = saturating(T, 6.5, 0.08, 1.03) + NOISE
    with_gaps = s.copy()
    with_gaps[::7] = np.nan
    times = T.copy()
    times[3] = np.nan
    keep = np.isfinite(with_gaps) & np.isfinite(times)
    a = fit_growth(times, with_gaps)
    b = fit_growth(T[keep], s[keep])
    assert (a.s_L, a.k_eff, a.s_0) == pytest.approx((b.s_L, b.k_eff, b.s_0), rel=1e-12)


def test_a_falling_or_reversed_series_has_no_fit():
    assert fit_growth(T, 5.0 - 0.03 * T) is None  # falls: no positive rise
    assert fit_growth(T[::-1], saturating(T, 6.5, 0.08)) is None  # time runs backwards
    assert fit_growth(T[:4], saturating(T[:4], 6.5, 0.08)) is None  # four points


def test_reasons_and_late_rise_exactly():
    from filament_lab_analysis.growth import _late_rise

    s = 1.03 + 5 * -np.expm1(-T / 8) + 0.02 * T + NOISE
    fit = fit_growth(T, s)
    rise = 1 + fit.s_L - fit.s_0
    assert fit.late_rise == pytest.approx(_late_rise(T, s)[0] / rise, rel=1e-12)
    assert fit.reason == (f"⟨s⟩ still rises by {fit.late_rise:.0%} of the fitted rise over the "
                          "last third of the run")
    short = fit_growth(T, 1.03 + 7.5 * -np.expm1(-0.005 * T) + NOISE)
    assert short.reason == (f"the run covers {short.k_T:.2g} of the 3 relaxation times 1/k_eff "
                            "needed")
    rng = np.random.default_rng(4)
    t = np.linspace(0, 100, 60)
    vague = fit_growth(t, saturating(t, 0.3, 0.05, 1.0) + rng.normal(0, 0.3, t.size))
    assert vague.reason == (f"s_L = {vague.s_L:.3g} ± {vague.s_L_err:.2g} is not determined to "
                            "25%")


def test_the_clock_origin_does_not_matter():
    """t is taken from the first frame: a series stamped 1000 s later fits the same."""
    s = saturating(T, 6.5, 0.08, 1.03) + NOISE
    a, b = fit_growth(T, s), fit_growth(T + 1000.0, s)
    assert (a.s_L, a.k_eff, a.s_0, a.k_T) == pytest.approx((b.s_L, b.k_eff, b.s_0, b.k_T),
                                                          rel=1e-9)
    t = np.linspace(0, 4, 60)
    counts = np.column_stack([smoluchowski(t, n, 600.0, 2.0, 0.3) for n in range(1, 5)])
    c, d = fit_smoluchowski(t, counts), fit_smoluchowski(t + 50.0, counts)
    assert (c.tau_s, c.t0_s, c.n_tot) == pytest.approx((d.tau_s, d.t0_s, d.n_tot), rel=1e-6)


def test_five_points_are_enough():
    t = np.array([0.0, 10, 20, 40, 80])
    assert fit_growth(t, saturating(t, 3.0, 0.1, 1.0)) is not None
    assert fit_growth(t[:4], saturating(t[:4], 3.0, 0.1, 1.0)) is None
    tt = np.linspace(0, 4, 5)
    counts = np.column_stack([smoluchowski(tt, n, 600.0, 2.0, 0.3) for n in range(1, 5)])
    assert fit_smoluchowski(tt, counts) is not None
    assert fit_smoluchowski(tt[:4], counts[:4]) is None
    assert fit_smoluchowski(tt, counts, t_max_s=tt[3]) is None  # only four frames up to t_max


def test_plateau_passes_only_a_saturated_fit():
    from filament_lab_analysis.growth import plateau

    saturated = fit_growth(T, saturating(T, 6.5, 0.08, 1.03) + NOISE)
    still_rising = fit_growth(T, 1.03 + 7.5 * -np.expm1(-0.005 * T) + NOISE)
    assert saturated.saturated and not still_rising.saturated
    assert plateau(saturated) is saturated
    assert plateau(still_rising) is None and plateau(None) is None


def test_late_rise_windows_by_hand():
    """The last third of the span, t ≥ t_0 + 2/3 (t_end − t_0), as numpy's polyfit and scipy's
    linregress see it; three points are enough, fewer give (0, ∞)."""
    from filament_lab_analysis.growth import _late_rise
    from scipy.stats import linregress

    t = 1.0 + np.array([0.0, 1, 2, 3, 4, 5.5, 5.9, 6.1, 7, 9])
    s = t**2 - 0.3 * np.cos(3 * t)
    late = t >= 7.0  # 1 + 9 · 2/3
    ref = linregress(t[late], s[late])
    span = np.ptp(t[late])
    rise, err = _late_rise(t, s)
    assert rise == pytest.approx(ref.slope * span, rel=1e-12)
    assert err == pytest.approx(ref.stderr * span, rel=1e-9)
    three = np.array([0.0, 1, 2, 2.5, 3])  # the last third is 2, 2.5, 3: a span of exactly 1
    ref = linregress(three[2:], np.sin(three[2:]))
    assert _late_rise(three, np.sin(three)) == pytest.approx((ref.slope, ref.stderr), rel=1e-9)
    assert _late_rise(np.array([0.0, 1, 2, 3, 3.5]), np.arange(5.0)) == (0.0, np.inf)


@pytest.mark.parametrize(("args", "reason"), [
    ((2.999, 5.0, 0.1, 0.0, 0.1, 5.0), "covers"),
    ((3.0, 5.0, 0.1, 0.0, 0.1, 5.0), None),
    ((9.0, 0.0, 0.0, 0.0, 0.1, 5.0), "not determined"),
    ((9.0, 0.5, 0.125, 0.0, 0.1, 1.5), None),            # s_L below one is a plateau too
    ((9.0, 0.5, 0.1251, 0.0, 0.1, 1.5), "not determined"),
    ((9.0, 4.0, 0.1, 0.5 + 2 * 0.2, 0.2, 5.0), None),    # 10 % of the rise + 2 errors, exactly
    ((9.0, 4.0, 0.1, 0.5 + 2 * 0.2 + 1e-9, 0.2, 5.0), "still rises"),
    ((9.0, 4.0, 0.1, 0.5 + 2.5 * 0.2, 0.2, 5.0), "still rises"),
    ((9.0, 4.0, 0.1, 0.5 + 1.5 * 0.2, 0.2, 5.0), None),
])
def test_the_saturation_criterion_at_its_edges(args, reason):
    """docs/analysis.md: k_eff·T ≥ 3, s_L > 0 with s_L_err ≤ s_L/4, k_eff known to 25 % too,
    and a late rise at most a tenth of the fitted rise plus two of its standard errors."""
    from filament_lab_analysis.growth import _verdict

    got = _verdict(*args, k_eff=2.0, k_eff_err=0.5)
    vague_rate = _verdict(*args, k_eff=2.0, k_eff_err=0.5001)
    if got is None:
        assert vague_rate == ("k_eff = 2 ± 0.5 /s is not determined to 25% (a rise faster than "
                              "the frames resolve?)")
    elif "still rises" not in got:
        assert vague_rate == got  # an earlier criterion speaks first
    assert (got is None) if reason is None else (reason in got)


def test_a_step_has_a_plateau_but_no_rate():
    """All of the rise between the first two frames: any k_eff faster than the frame interval
    fits as well, so s_L is known, k_eff is not, and the fit is not the run's plateau. (Before
    this criterion the step was 'saturated' with k_eff = 398 ± 10²⁰ /s.) A straight rise has its
    best k_eff at the searched range's lower edge: no fit."""
    t = np.linspace(0, 10, 50)
    assert fit_growth(t, 1.0 + 0.3 * t) is None
    step = fit_growth(t, np.where(t > 0, 4.0, 1.0))
    assert step.s_L == pytest.approx(3.0) and not step.saturated
    assert "k_eff" in step.reason and "not determined" in step.reason


def test_times_must_run_forward():
    s = saturating(T, 6.5, 0.08, 1.03) + NOISE
    repeated = T.copy()
    repeated[1] = repeated[0]  # a repeated first stamp is still a series in time order
    assert fit_growth(repeated, s) is not None
    assert fit_growth(np.full(T.size, 3.0), s) is None  # one instant
    swapped = T.copy()
    swapped[[-1, -2]] = swapped[[-2, -1]]
    assert fit_growth(swapped, s) is None
    counts = np.column_stack([smoluchowski(T, n, 600.0, 2.0, 0.3) for n in range(1, 5)])
    assert fit_smoluchowski(repeated, counts) is not None
    assert fit_smoluchowski(np.full(T.size, 3.0), counts) is None
    assert fit_smoluchowski(swapped, counts) is None


def test_the_fit_is_tight():
    """The bounded search stops at 10⁻¹⁰ in log k_eff: k_eff agrees with a least-squares fit
    run to its tolerance limit to 10⁻⁸."""
    from scipy.optimize import least_squares

    s = saturating(T, 6.5, 0.08, 1.03) + NOISE
    ref = least_squares(lambda p: saturating(T, *p) - s, x0=(6.0, 0.07, 1.0), xtol=1e-15,
                        ftol=1e-15, gtol=1e-15)
    fit = fit_growth(T, s)
    assert fit.k_eff == pytest.approx(ref.x[1], rel=1e-8)
    assert fit.s_L == pytest.approx(ref.x[0], rel=1e-8)


def test_smoluchowski_defaults_to_no_shift():
    t = np.array([0.0, 1.0, 3.0])
    x = t / 2.0
    assert smoluchowski(t, 1, 50.0, 2.0) == pytest.approx(50.0 / (1 + x) ** 2, rel=1e-12)


@pytest.mark.parametrize(("t", "singles", "first", "start"), [
    # N_tot = 113 + 13, τ_s = the time singles halve (t = 3, at exactly 50), t0 = 0.1 · 3.
    ([0, 1, 2, 3, 4], [100, 80, 60, 50, 40], [100, 10, 2, 1], (126, 3.0, 0.3)),
    # They halve only at the last frame: τ_s = 4 (and one index in the halving).
    ([0, 1, 2, 3, 4], [100, 80, 70, 60, 50], [100, 10, 2, 1], (126, 4.0, 0.4)),
    # They never halve: the whole run; s_2/s_1 = 20 at the start, not clipped above.
    ([0, 1, 2, 3, 4], [100, 90, 80, 70, 60], [1, 20, 0, 0], (41, 4.0, 80.0)),
    # Halved at a repeated first stamp (t = 0): the whole run instead; t0 at least 10⁻³ τ_s.
    ([0, 0, 1, 2, 3], [100, 40, 30, 20, 10], [100, 0, 0, 0], (100, 3.0, 0.003)),
    # Halved at t = 0.5.
    ([0, 0.5, 1, 1.5, 2], [100, 40, 30, 20, 10], [100, 10, 0, 0], (120, 0.5, 0.05)),
])
def test_the_smoluchowski_start_by_hand(t, singles, first, start):
    from filament_lab_analysis.growth import _smoluchowski_start

    c = np.array([[s, 15, 3, 1] for s in singles], dtype=float)
    c[0] = first
    assert _smoluchowski_start(np.array(t, float), c) == pytest.approx(start, rel=1e-12)


def test_smoluchowski_fit_of_few_tracers_equals_an_independent_weighted_fit():
    """Six tracers: counts below two carry the weight of one (σ = √max(c, 1)); the fit equals a
    least-squares fit of the same weighted residual, and τ_s's error its covariance."""
    from scipy.optimize import least_squares

    rng = np.random.default_rng(3)
    t = np.linspace(0, 6, 40)
    exact = np.column_stack([smoluchowski(t, n, 6.0, 1.5, 0.2) for n in range(1, 5)])
    counts = rng.poisson(exact).astype(float)
    counts[0, 0] = max(counts[0, 0], 3.0)
    fit = fit_smoluchowski(t, counts)
    sigma = np.sqrt(np.maximum(counts, 1.0))

    def resid(p):
        model = np.column_stack([smoluchowski(t, n, p[0], p[1], p[2]) for n in range(1, 5)])
        return ((model - counts) / sigma).ravel()

    ref = least_squares(resid, x0=(fit.n_tot * 1.1, fit.tau_s * 0.9, fit.t0_s + 0.05),
                        bounds=([0, 1e-12, 0], [np.inf] * 3), xtol=1e-15, ftol=1e-15,
                        gtol=1e-15)
    assert (fit.n_tot, fit.tau_s, fit.t0_s) == pytest.approx(tuple(ref.x), rel=1e-4)
    jac = ref.jac
    cov = np.linalg.inv(jac.T @ jac) * (2 * ref.cost / (counts.size - 3))
    assert fit.tau_err_s == pytest.approx(np.sqrt(cov[1, 1]), rel=1e-3)
    assert fit.k == pytest.approx(2 / (fit.tau_s * fit.n_tot), rel=1e-12)


def test_smoluchowski_fit_of_exactly_one_single_and_t_max():
    """A normalised solution (N_tot = 1, one single at the start) is fitted; t_max_s is the
    last time used, measured from the first frame, and a frame at exactly t_max counts."""
    t = 5.0 + np.linspace(0, 4, 9)
    counts = np.column_stack([smoluchowski(t - 5.0, n, 1.0, 2.0) for n in range(1, 5)])
    fit = fit_smoluchowski(t, counts)
    assert fit is not None and fit.tau_s == pytest.approx(2.0, rel=1e-4)
    assert fit.t_max_s == pytest.approx(4.0)
    cut = fit_smoluchowski(t, counts, t_max_s=t[4])
    assert cut is not None and cut.t_max_s == pytest.approx(2.0)
    no_singles = counts.copy()
    no_singles[0, 0] = 0.0
    assert fit_smoluchowski(t, no_singles) is None


def test_time_order_by_hand():
    from filament_lab_analysis.growth import _in_time_order

    assert _in_time_order(np.array([0.0, 0, 0, 0, 1]))
    assert _in_time_order(np.array([0.0, 1, 1, 1, 1]))
    assert not _in_time_order(np.array([0.0, 1, 2, 3]))
    assert not _in_time_order(np.array([0.0, 1, 2, 4, 3]))
    assert not _in_time_order(np.full(6, 2.0))


def test_the_clock_unit_does_not_matter():
    """The same run in milliseconds and in kiloseconds: the search range scales with the run,
    so k_eff scales by 10³ and 10⁻³ and nothing else moves."""
    s = saturating(T, 6.5, 0.08, 1.03) + NOISE
    a = fit_growth(T, s)
    for unit in (1e-5, 1e-3, 1e3):
        b = fit_growth(T * unit, s)
        assert b.k_eff == pytest.approx(a.k_eff / unit, rel=1e-7)
        assert (b.s_L, b.s_0, b.k_T) == pytest.approx((a.s_L, a.s_0, a.k_T), rel=1e-7)


def test_errors_of_a_short_series_equal_curve_fits():
    """Eight points: the residual variance is divided by n − 3 as in curve_fit."""
    from scipy.optimize import curve_fit

    t = np.array([0.0, 1, 2, 4, 6, 9, 13, 20])
    s = saturating(t, 3.0, 0.3, 1.02) + np.array([0.03, -0.02, 0.04, -0.05, 0.01, 0.02, -0.03,
                                                   0.02])
    fit = fit_growth(t, s)
    popt, pcov = curve_fit(saturating, t, s, p0=(3.0, 0.3, 1.0))
    assert (fit.s_L_err, fit.k_eff_err) == pytest.approx(tuple(np.sqrt(np.diag(pcov))[:2]),
                                                         rel=1e-4)


def test_smoluchowski_fit_below_one_cluster():
    """A solution normalised to N_tot = 0.5 (fractions of the tracers): the fit's lower bound on
    N_tot is 0, not 1."""
    t = np.linspace(0, 4, 9)
    counts = np.column_stack([smoluchowski(t, n, 0.5, 2.0) for n in range(1, 5)])
    fit = fit_smoluchowski(t, counts)
    assert fit.n_tot == pytest.approx(0.5, rel=1e-4) and fit.tau_s == pytest.approx(2.0,
                                                                                     rel=1e-4)


@pytest.mark.parametrize("k_t,shown", [(2.996, "2.99"), (1.2349, "1.23"), (1.0, "1"),
                                       (0.5, "0.5"), (0.0123, "0.012"), (0.999, "1")])
def test_the_short_run_message_rounds_down_and_never_says_3_of_3(k_t, shown):
    """By hand: from one relaxation time up the count is cut to two decimals (2.996 would
    round to "3 of the 3", the number the run lacks), below it two significant figures."""
    from filament_lab_analysis.growth import _verdict

    reason = _verdict(k_t, 5.0, 0.1, 0.0, 0.1, 5.0, k_eff=0.01, k_eff_err=0.0001)
    assert reason == f"the run covers {shown} of the 3 relaxation times 1/k_eff needed"


def test_a_relaxation_within_one_passage_is_the_start_not_the_plateau():
    """⟨s⟩ rises from 1 to 1.01 in 8 s and stays there (a random layout's first pairs), as a
    collapse run at N_t = 100 did over its first 3 t* (t* = 73 s): the fit passes every other
    test of saturation, and the live forecast gave it 89 % of its weight, 0.02 against a
    plateau of 1.42. Given t*, a 1/k_eff under one passage is not the plateau; a relaxation
    of several passages still is."""
    rng = np.random.default_rng(3)
    t = np.arange(0, 219.0, 1.0)
    s = saturating(t, 0.01, 1 / 8.0) + rng.normal(0, 2e-4, len(t))
    alone = fit_growth(t, s)
    assert alone.saturated and 1 / alone.k_eff == pytest.approx(8.0, rel=0.1)
    judged = fit_growth(t, s, min_tau_s=73.0)
    assert not judged.saturated and judged.s_L == pytest.approx(alone.s_L, rel=1e-12)
    assert judged.reason.startswith("⟨s⟩(t) relaxes in 1/k_eff = ")
    assert "within one passage (t* = 73 s)" in judged.reason
    slow = np.arange(0, 3000.0, 5.0)
    s = saturating(slow, 1.4, 1 / 500.0) + rng.normal(0, 2e-3, len(slow))
    assert fit_growth(slow, s, min_tau_s=73.0).saturated  # τ = 6.8 t*
    assert fit_growth(slow, s, min_tau_s=480.0).saturated  # τ just over t*
    assert not fit_growth(slow, s, min_tau_s=520.0).saturated  # and just under
