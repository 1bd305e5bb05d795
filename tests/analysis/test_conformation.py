import numpy as np
import pytest
from filament_lab_analysis.conformation import TangentCorrelation


def _chain(angles, b=1.0):
    steps = b * np.column_stack([np.cos(angles), np.sin(angles)])
    return np.vstack([np.zeros(2), np.cumsum(steps, axis=0)])


def test_straight_chain_never_decays():
    tc = TangentCorrelation(10).compute(_chain(np.zeros(9), b=0.5))
    assert np.allclose(tc.correlation, 1.0) and tc.bond_length_m == pytest.approx(0.5)
    assert tc.lp_m is None and tc.lp_kappa_m is None
    assert np.allclose(tc.s_m, 0.5 * np.arange(9))


def test_exact_alternating_chain():
    alpha = 0.3
    tc = TangentCorrelation(9).compute(_chain(np.array([0, alpha] * 4)))
    expect = [1.0 if k % 2 == 0 else np.cos(alpha) for k in range(8)]
    assert np.allclose(tc.correlation, expect)


def test_exact_arc():
    alpha = 0.1
    tc = TangentCorrelation(12).compute(_chain(alpha * np.arange(11)))
    assert np.allclose(tc.correlation, np.cos(alpha * np.arange(11)))


@pytest.mark.parametrize("lp", [5.0, 20.0, 80.0])
def test_worm_like_chains_of_known_lp(lp):
    rng = np.random.default_rng(int(lp))
    n, b = 37, 1.0
    tc = TangentCorrelation(n)
    for _ in range(400):
        turns = rng.normal(0, np.sqrt(2 * b / lp), n - 2)
        tc.push(_chain(rng.uniform(0, 6.3) + np.concatenate([[0], np.cumsum(turns)]), b))
    assert tc.lp_m == pytest.approx(lp, rel=0.08)
    assert tc.lp_kappa_m == pytest.approx(tc.lp_m / 2)
    assert tc.n_frames == 400


@pytest.mark.parametrize("lp", [0.3, 2.0, 15.0])
def test_decay_length_fit_equals_curve_fit(lp):
    from filament_lab_analysis.conformation import fit_decay_length
    from scipy.optimize import curve_fit

    rng = np.random.default_rng(int(lp * 10))
    s = np.arange(1, 30) * 0.5
    c = np.exp(-s / lp) + rng.normal(0, 0.01, s.size)
    keep = np.arange(len(c)) < (np.nonzero(c <= 0)[0][0] if (c <= 0).any() else len(c))
    s, c = s[keep], c[keep]
    (expected,), _ = curve_fit(lambda x, length: np.exp(-x / length), s, c, p0=(lp,))
    assert fit_decay_length(s, c, guess=-s[-1] / np.log(c[-1])) == pytest.approx(expected,
                                                                                  rel=1e-6)


def _wormlike(rng, n, lp, b=1.0):
    return _chain(np.cumsum(rng.normal(0, np.sqrt(b / lp), n - 1)), b=b)


@pytest.mark.parametrize("window", [1, 5, 12])
def test_rolling_window_equals_a_fresh_count_of_the_last_frames(window):
    """window_frames: after 30 frames the running sums equal those of a fresh object given the
    last `window` frames only (frames of different lengths and bond lengths)."""
    rng = np.random.default_rng(window)
    frames = [_wormlike(rng, 10, 6.0, b=rng.uniform(0.8, 1.2)) for _ in range(30)]
    rolling = TangentCorrelation(10, window_frames=window)
    for frame in frames:
        rolling.push(frame)
    fresh = TangentCorrelation(10).compute(np.array(frames[-window:]))
    assert rolling.bond_length_m == pytest.approx(fresh.bond_length_m, rel=1e-12)
    np.testing.assert_allclose(rolling.s_m, fresh.s_m, rtol=1e-12)
    np.testing.assert_allclose(rolling.correlation, fresh.correlation, rtol=1e-9, atol=1e-12)
    assert (rolling.lp_m is None) == (fresh.lp_m is None)
    if fresh.lp_m is not None:
        assert rolling.lp_m == pytest.approx(fresh.lp_m, rel=1e-6)


def test_empty_short_and_degenerate_chains():
    tc = TangentCorrelation(5)
    assert np.isnan(tc.bond_length_m) and tc.lp_m is None and len(tc.s_m) == 0
    tc.push(np.array([[0.0, 0.0]]))  # one bead: no bond, ignored
    assert np.isnan(tc.bond_length_m)
    tc.push(np.array([[0.0, 0.0], [1.0, 0.0]]))  # two beads: one bond, lag 0 only
    assert tc.bond_length_m == 1.0 and tc.correlation.tolist() == [1.0] and tc.lp_m is None
    tc = TangentCorrelation(5)
    tc.push(np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [2.0, 0.0]]))  # a zero-length bond
    assert tc.bond_length_m == pytest.approx(2.0 / 3)
    # The zero-length bond has no tangent (0): its lags count with correlation 0.
    assert tc.correlation[0] == pytest.approx(2 / 3)
    assert eval(repr(TangentCorrelation(7, window_frames=3)),
                {"TangentCorrelation": TangentCorrelation}).window_frames == 3


def test_lp_kappa_is_half_lp():
    rng = np.random.default_rng(2)
    tc = TangentCorrelation(30).compute(np.array([_wormlike(rng, 30, 8.0) for _ in range(50)]))
    assert tc.lp_kappa_m == pytest.approx(tc.lp_m / 2)


def test_three_beads_give_the_exact_decay_length():
    """N = 3: lags 0 and 1 only, c = [1, cos θ], so ℓ_p = −b / ln cos θ exactly (b in m)."""
    theta, b = 0.4, 0.012
    tc = TangentCorrelation(3).compute(_chain(np.array([0.7, 0.7 + theta]), b=b))
    assert tc.lp_m == pytest.approx(-b / np.log(np.cos(theta)), rel=1e-8)


def test_correlation_is_blind_to_scale_rotation_and_translation():
    """Tangents are unit vectors: a chain in mm, rotated and shifted, has the same c(s), and
    s scales with the bond length."""
    rng = np.random.default_rng(5)
    chain = np.array([_wormlike(rng, 15, 4.0) for _ in range(50)])
    rot = np.array([[np.cos(1.1), -np.sin(1.1)], [np.sin(1.1), np.cos(1.1)]])
    moved = 1e-3 * chain @ rot.T + np.array([0.3, -0.2])
    a, m = TangentCorrelation(15).compute(chain), TangentCorrelation(15).compute(moved)
    np.testing.assert_allclose(m.correlation, a.correlation, rtol=1e-9)
    np.testing.assert_allclose(m.s_m, 1e-3 * a.s_m, rtol=1e-9)
    assert m.lp_m == pytest.approx(1e-3 * a.lp_m, rel=1e-6)


def test_the_fit_stops_at_the_first_lag_where_correlation_reaches_zero():
    """Bonds (2, 0), (1, 1), (0, 2), (−1, 1) turn by 45° each, in integer coordinates so that
    c at lag 2 is exactly 0 (lag 3 is negative). Only lags 0 and 1 are fitted: c(1) = cos 45°,
    so ℓ_p = −b / ln cos 45° with b the mean bond length."""
    beads = np.cumsum([[0, 0], [2, 0], [1, 1], [0, 2], [-1, 1]], axis=0).astype(float)
    tc = TangentCorrelation(5).compute(beads)
    assert tc.correlation[2] == 0.0 and tc.correlation[3] < 0
    b = (4 + 2 * np.sqrt(2)) / 4
    assert tc.lp_m == pytest.approx(-b / np.log(np.cos(np.pi / 4)), rel=1e-8)


def test_all_beads_at_one_point_have_no_lp():
    tc = TangentCorrelation(4).compute(np.zeros((4, 2)))
    assert tc.correlation[0] == 0.0 and tc.lp_m is None


@pytest.mark.parametrize(("one_minus_c", "is_rod"), [(0.5e-9, True), (1.5e-9, False)])
def test_a_correlation_within_1e_9_of_one_is_a_rod(one_minus_c, is_rod):
    """The rigid-rod threshold: c at the last lag within 10⁻⁹ of 1 gives None, beyond it a
    decay length (an arc of angle θ per bond, c(k) = cos kθ)."""
    n = 6
    theta = np.arccos(1 - one_minus_c) / (n - 2)
    tc = TangentCorrelation(n).compute(_chain(theta * np.arange(n - 1)))
    assert 1 - tc.correlation[-1] == pytest.approx(one_minus_c, rel=1e-3)
    assert (tc.lp_m is None) == is_rod


def test_a_stiff_worm_in_metres_is_fitted():
    """ℓ_p ≫ L in metres: 1 mm bonds and ℓ_p = 1 m, as an exact exponential and as a
    three-bead chain bent by arccos(e^(−b/ℓ_p)); the guess from the last lag must bracket ℓ_p."""
    from filament_lab_analysis.conformation import fit_decay_length

    s = 1e-3 * np.arange(20)
    assert fit_decay_length(s, np.exp(-s / 1.0), guess=-s[-1] / np.log(np.exp(-s[-1] / 1.0))) \
        == pytest.approx(1.0, rel=1e-7)
    theta = np.arccos(np.exp(-1e-3 / 1.0))
    tc = TangentCorrelation(3).compute(_chain(np.array([0.0, theta]), b=1e-3))
    assert tc.lp_m == pytest.approx(1.0, rel=1e-6)


@pytest.mark.parametrize("guess", [0.0, -1.0, np.nan, np.inf])
def test_a_guess_that_is_not_a_positive_length_gives_none(guess):
    from filament_lab_analysis.conformation import fit_decay_length

    s = np.arange(5.0)
    assert fit_decay_length(s, np.exp(-s / 2.0), guess=guess) is None


@pytest.mark.parametrize(("factor", "found"), [(2e-3, True), (0.5e-3, False), (999.0, True),
                                               (1001.0, False)])
def test_the_search_spans_1e_minus_3_to_1e3_times_the_guess(factor, found):
    """An exact exponential of decay length factor × guess is found inside the documented range
    and gives None beyond either edge."""
    from filament_lab_analysis.conformation import fit_decay_length

    guess = 1e-3
    s = np.linspace(0.0, 5.0, 30) * factor * guess
    ell = fit_decay_length(s, np.exp(-s / (factor * guess)), guess=guess)
    if found:
        assert ell == pytest.approx(factor * guess, rel=1e-7)
    else:
        assert ell is None


def test_an_arc_held_over_every_frame_is_not_a_decay():
    """A chain bent into a half circle: C(s) = cos(πs/ℓ_c) exactly, which an exponential misses
    by 0.14 rms before C reaches 0 (docs/analysis.md, ℓ_p)."""
    tc = TangentCorrelation(41).compute(_chain(np.linspace(0, np.pi, 40)))
    np.testing.assert_allclose(tc.correlation, np.cos(np.pi * np.arange(40) / 39), atol=1e-12)
    assert tc.lp_m is None and tc.lp_kappa_m is None
    assert tc.lp_withheld.startswith("exp(−s/ℓ_p) misses the tangent correlation by 0.14 rms "
                                     "over its first 20 lags")


def test_a_travelling_wave_swings_back_and_is_withheld():
    """A snake θ(k) = 1.5 sin(2πk/10 + φ) over 24 phases: C falls below 0 and comes back to 1
    at lag 10, the wave's period."""
    tc = TangentCorrelation(37)
    for phase in np.linspace(0, 2 * np.pi, 24, endpoint=False):
        tc.push(_chain(1.5 * np.sin(2 * np.pi * np.arange(36) / 10 + phase)))
    c = tc.correlation
    assert c[3] < 0 < c[2] and c[10] == pytest.approx(1.0)
    assert tc.lp_m is None
    assert tc.lp_withheld == ("the tangent correlation crosses 0 at s = 3 m and comes back to "
                              "1.00 (above 0.2): a held coil or wave, not an exponential decay")


@pytest.mark.parametrize("back, withheld", [(0.19, False), (0.21, True)])
def test_the_return_limit_is_0_2(back, withheld):
    """C(s) = 1, 0.5, 0, ``back`` fed through the running sums: lags 0 and 1 fit exactly, and
    lag 3 comes back to just under or just over the 0.2 limit."""
    tc = TangentCorrelation(5)
    tc._sums[:] = [4.0, 3 * 0.5, 0.0, back]
    tc._counts[:] = [4, 3, 2, 1]
    tc._bond_sum, tc._bonds = 4.0, 4
    assert (tc.lp_m is None) is withheld
    assert (tc.lp_withheld is not None) is withheld


def test_worm_like_chains_are_never_withheld():
    rng = np.random.default_rng(9)
    for lp in (2.0, 6.0, 30.0):
        chains = np.array([_wormlike(rng, 37, lp) for _ in range(200)])
        tc = TangentCorrelation(37).compute(chains)  # bends of variance b/lp: C = e^(−s/2lp)
        assert tc.lp_withheld is None and tc.lp_m == pytest.approx(2 * lp, rel=0.1)
