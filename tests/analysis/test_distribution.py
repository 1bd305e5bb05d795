import numpy as np
import pytest
from filament_lab_analysis.distribution import fit_power_law_cutoff, mean_size, size_pdf


def test_exact_pdf_and_mean():
    counts = np.array([0, 4, 2, 0, 2])  # four singletons, two pairs, two quads
    s, p = size_pdf(counts)
    assert s.tolist() == [1, 2, 4] and p.tolist() == [0.5, 0.25, 0.25]
    assert mean_size(counts) == (4 + 4 + 8) / 8  # N_t / number of clusters


def test_too_few_sizes():
    assert fit_power_law_cutoff(np.array([0, 5, 3, 1])) is None


@pytest.mark.parametrize("gamma, s_star", [(1.5, 20.0), (2.3, 8.0), (0.5, 50.0)])
def test_recovers_model_from_samples(gamma, s_star):
    rng = np.random.default_rng(1)
    s = np.arange(1, 400)
    p = s ** -gamma * np.exp(-s / s_star)
    sample = rng.choice(s, size=200_000, p=p / p.sum())
    fit = fit_power_law_cutoff(np.bincount(sample))
    assert fit.gamma == pytest.approx(gamma, abs=5 * fit.gamma_err + 0.05)
    assert fit.s_star == pytest.approx(s_star, rel=0.15)
    assert fit.gamma_err < 0.1
