import numpy as np
import pytest
from sim_node.sweeping import SweepHalted, count_clusters, run_sweeping, sweep_once
from support import periodic_cluster_sizes


def test_the_si_rule_by_hand():
    """L = 12, w = 2, vertical band at x = 5 on row y = 0."""
    cells = np.array([[3, 0], [4, 0], [5, 0], [6, 0], [7, 0], [2, 0], [5, 1]])
    out = sweep_once(cells, L=12, w=2, vertical=True, x=5)
    # x−w < x_t < x, i.e. x_t = 4, goes to x−w−1 = 2, occupied, so slides on to 1.
    # x ≤ x_t < x+w, i.e. 5 and 6, go to x+w+1 = 8 and then 9; 3 (= x−w) and 7 (= x+w) stay.
    assert sorted(map(tuple, out[:6])) == [(1, 0), (2, 0), (3, 0), (7, 0), (8, 0), (9, 0)]
    assert tuple(out[6]) == (8, 1)
    horizontal = sweep_once(cells[:, ::-1], L=12, w=2, vertical=False, x=5)
    assert sorted(map(tuple, horizontal[:6, ::-1])) == sorted(map(tuple, out[:6]))


def test_sliding_wraps_around_the_torus():
    out = sweep_once(np.array([[1, 3], [0, 3]]), L=10, w=1, vertical=True, x=1)
    # x_t = 1 goes to x+w+1 = 3; x_t = 0 sits at x−w and stays.
    assert sorted(map(tuple, out)) == [(0, 3), (3, 3)]
    out = sweep_once(np.array([[0, 0], [9, 0]]), L=10, w=2, vertical=True, x=0)
    # 9 (x−1) goes to x−w−1 = −3 ≡ 7; 0 goes to x+w+1 = 3.
    assert sorted(map(tuple, out)) == [(3, 0), (7, 0)]


def test_halts_when_no_free_site_is_left():
    row = [[x, 0] for x in range(10) if x != 5]  # row full except the band centre
    with pytest.raises(SweepHalted, match="no free site"):
        sweep_once(np.array(row), L=10, w=2, vertical=True, x=5)


def test_cluster_count_matches_scipy_on_the_torus():
    rng = np.random.default_rng(0)
    for density in (0.05, 0.3, 0.55):
        sites = rng.choice(400, int(400 * density), replace=False)
        cells = np.column_stack([sites // 20, sites % 20])
        assert count_clusters(cells, L=20) == len(periodic_cluster_sizes(cells, 20))


def test_run_is_deterministic_and_conserves_tracers():
    a = run_sweeping(L=50, n_tracers=300, w=3, n_sweeps=200, seed=4, record_every=50)
    b = run_sweeping(L=50, n_tracers=300, w=3, n_sweeps=200, seed=4, record_every=50)
    assert np.array_equal(a.n_clusters, b.n_clusters) and a.halted_at is None
    assert a.positions.shape == (5, 300, 2) and a.bands.shape == (200, 2)
    for cells in a.positions:
        assert len({tuple(c) for c in cells}) == 300
    for k, cells in enumerate(a.positions):  # against scipy's labelling, not the run's own
        sizes = periodic_cluster_sizes(cells, 50)
        assert a.n_clusters[50 * k] == len(sizes) and sizes.sum() == 300
        assert a.mean_cluster_size[50 * k] == pytest.approx(sizes.mean(), rel=1e-12)


def test_mean_size_saturates():
    runs = [run_sweeping(L=100, n_tracers=800, w=5, n_sweeps=3000, seed=s).mean_cluster_size
            for s in range(3)]
    s = np.mean(runs, axis=0)
    assert s[-1000:].mean() > 5 * s[0]
    assert s[1000:2000].mean() == pytest.approx(s[2000:].mean(), rel=0.1)


def test_long_time_size_grows_like_w_squared():
    """Paper Fig. 4 / SI 5: ⟨s⟩_L ∝ W² for W ≪ L (W = 2w + 1)."""
    widths, sizes = [], []
    for w in (2, 3, 4, 5, 6):
        late = [run_sweeping(L=100, n_tracers=800, w=w, n_sweeps=2500, seed=s)
                .mean_cluster_size[1000:].mean() for s in range(4)]
        widths.append(2 * w + 1)
        sizes.append(np.mean(late) - 1)
    slope = np.polyfit(np.log(widths), np.log(sizes), 1)[0]
    assert 1.6 <= slope <= 2.4, slope


@pytest.mark.parametrize("kwargs", [dict(w=0), dict(w=50), dict(n_tracers=0),
                                    dict(n_tracers=10001), dict(n_sweeps=-1)])
def test_bad_parameters(kwargs):
    args = dict(L=100, n_tracers=10, w=2, n_sweeps=1) | kwargs
    with pytest.raises(ValueError):
        run_sweeping(**args)
