"""filament_lab.results and .measure: seed statistics, Welch differences, the bootstrap over
points and the τ / t* readings, each on a case whose answer is known by hand."""

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest
from filament_lab.results import difference, group_points, power_law, seed_stats
from filament_lab_analysis.summary import RunSummary

from filament_lab import measure


@dataclass
class FakeRun:
    name: str
    record: RunSummary
    params: dict = field(default_factory=dict)
    source: str = "sweep"
    summary: dict | None = None
    timeseries: Path | None = None
    long_enough: bool = False


def _run(name, *, seed, timeseries=None, **fields):
    params = {"kappa": str(fields.pop("kappa", 1.0)), "seed": str(seed)}
    record = RunSummary(**{"n_frames": 10, "n_tracers": 600, "n_beads": 9,
                           "arena_diameter_m": 50.0, **fields})
    return FakeRun(name=name, record=record, params=params, timeseries=timeseries)


def test_seed_stats_by_hand():
    st = seed_stats([1.0, 2.0, 3.0])
    assert st["mean"] == 2.0 and st["sd"] == pytest.approx(1.0) and st["n"] == 3
    assert st["sem"] == pytest.approx(1 / np.sqrt(3))
    half = 4.302652729749464 / np.sqrt(3)  # Student t(0.975, 2)
    assert st["ci95"] == pytest.approx([2 - half, 2 + half])
    assert seed_stats([5.0]) == {"n": 1, "mean": 5.0, "sd": None, "sem": None, "ci95": None}
    assert seed_stats([])["mean"] is None


def test_welch_difference_by_hand():
    # Equal variances 1, n = 3 each: se = √(2/3), Welch's ν = 4, t(0.975, 4) = 2.7764451.
    d = difference([4.0, 5.0, 6.0], [1.0, 2.0, 3.0])
    half = 2.7764451051977987 * np.sqrt(2 / 3)
    assert d["difference"] == 3.0 and d["ci95"] == pytest.approx([3 - half, 3 + half])
    assert d["resolved"]
    close = difference([1.0, 2.0, 3.0], [1.5, 2.5, 3.5])
    assert not close["resolved"] and close["difference"] == pytest.approx(-0.5)
    one = difference([4.0], [1.0, 2.0])
    assert one["ci95"] is None and not one["resolved"]


def test_the_bootstrap_draws_points_with_all_their_seeds():
    """Four points off the line y = x² by ±20 %, each with ten seeds that agree to 1 %: the
    Student interval over 40 runs counts the seeds as independent evidence and is narrow; the
    bootstrap over points knows there are four and is wide."""
    rng = np.random.default_rng(0)
    centres = np.array([0.1, 0.15, 0.25, 0.4])
    offsets = np.array([1.2, 0.8, 1.2, 0.8])
    x = np.repeat(centres, 10)
    y = np.repeat(centres**2 * offsets, 10) * np.exp(rng.normal(0, 0.01, 40))
    groups = np.repeat(np.arange(4), 10)
    fit = power_law(x, y, groups)
    assert fit["n"] == 40 and fit["n_points"] == 4
    student = np.diff(fit["exponent_ci95"])[0]
    boot = np.diff(fit["exponent_ci95_bootstrap"])[0]
    assert boot > 2 * student
    alone = power_law(x, y)  # every run its own point: as narrow as Student's
    assert np.diff(alone["exponent_ci95_bootstrap"])[0] < boot / 2
    exact = power_law(np.array([0.1, 0.2, 0.4]), np.array([0.01, 0.04, 0.16]))
    assert exact["exponent"] == pytest.approx(2.0) and exact["exponent_ci95_bootstrap"] == \
        pytest.approx([2.0, 2.0])
    assert power_law(np.array([0.1, 0.2]), np.array([1.0, 2.0])) is None


def test_points_group_seeds_and_nothing_else():
    runs = [_run(f"k{k}_s{s}", seed=s, kappa=k) for k in (0.1, 3.0) for s in (0, 1, 2)]
    points = group_points(runs)
    assert [len(p.runs) for p in points] == [3, 3]
    assert points[0].label == "N = 9, κ = 0.1, N_t = 600"


def _write_series(path, t, size, n_clusters):
    rows = ["t,mean_cluster_size,n_clusters"] + [f"{a},{b},{c}" for a, b, c in
                                                zip(t, size, n_clusters)]
    path.write_text("\n".join(rows) + "\n")
    return path


def test_tau_readings_of_exact_series(tmp_path):
    """⟨s⟩ = 1 + 10 (1 − e^(−t/400)): Eq. 1 free and forced both give τ = 400; N_c = 100 +
    500 e^(−t/150) gives the N_c reading's 150; the level reached is ⟨s⟩ − 1 over the last
    tenth, by hand."""
    t = np.arange(0.0, 4000.0, 2.0)
    size = 1 + 10 * -np.expm1(-t / 400)
    n_c = 100 + 500 * np.exp(-t / 150)
    run = _run("a", seed=0, timeseries=_write_series(tmp_path / "ts.csv", t, size, n_c))
    taus = measure._tau_fits(run)
    assert taus["eq1_free"] == pytest.approx(400, rel=1e-6)
    assert taus["eq1_forced"] == pytest.approx(400, rel=1e-6)
    assert taus["n_clusters"] == pytest.approx(150, rel=1e-6)
    assert taus["weight_average"] is None  # no such column
    tail = size[t >= t[-1] - 0.1 * t[-1]]
    assert measure._observed(run) == pytest.approx(tail.mean() - 1)


def test_a_start_above_one_separates_the_free_and_forced_readings(tmp_path):
    """⟨s⟩ = 1.2 + 8.8 (1 − e^(−t/400)): the free fit finds τ = 400; forced through 1 it
    cannot follow the start and its τ differs."""
    t = np.arange(0.0, 4000.0, 2.0)
    size = 1.2 + 8.8 * -np.expm1(-t / 400)
    run = _run("a", seed=0, timeseries=_write_series(tmp_path / "ts.csv", t, size, 600 / size))
    taus = measure._tau_fits(run)
    assert taus["eq1_free"] == pytest.approx(400, rel=1e-6)
    assert abs(taus["eq1_forced"] / 400 - 1) > 0.02


def test_orderings_by_seed(tmp_path):
    """At N = 9, κ = 0.1 reaches 6 ± 0.1 and κ = 3 reaches 3 ± 0.1 over three seeds
    (flexible collects more, resolved); κ = 10 reaches 3 ± 1 (not resolved against κ = 3)."""
    runs = []
    t = np.arange(0.0, 1000.0, 10.0)
    for kappa, levels in ((0.1, (5.9, 6.0, 6.1)), (3.0, (2.9, 3.0, 3.1)), (10.0, (2.0, 3.0, 4.0))):
        for seed, level in enumerate(levels):
            path = _write_series(tmp_path / f"{kappa}_{seed}.csv", t, np.full(len(t), 1 + level),
                                 np.full(len(t), 100.0))
            runs.append(_run(f"{kappa}_{seed}", seed=seed, kappa=kappa, timeseries=path,
                             saturated=True, s_L=level))
    rows = measure.orderings(group_points(runs))["flexible"]
    assert [r["verdict"] for r in rows] == [
        "yes", "not resolved: the seed scatter is larger than the difference"]
    assert rows[0]["difference"] == pytest.approx(3.0)
