import numpy as np
import pytest
from analysis.conformation import TangentCorrelation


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
    from analysis.conformation import fit_decay_length
    from scipy.optimize import curve_fit

    rng = np.random.default_rng(int(lp * 10))
    s = np.arange(1, 30) * 0.5
    c = np.exp(-s / lp) + rng.normal(0, 0.01, s.size)
    keep = np.arange(len(c)) < (np.nonzero(c <= 0)[0][0] if (c <= 0).any() else len(c))
    s, c = s[keep], c[keep]
    (expected,), _ = curve_fit(lambda x, length: np.exp(-x / length), s, c, p0=(lp,))
    assert fit_decay_length(s, c, guess=-s[-1] / np.log(c[-1])) == pytest.approx(expected,
                                                                                  rel=1e-6)
