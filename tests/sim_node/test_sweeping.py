import numpy as np
import pytest
from filament_lab_sim.sweeping import SweepHalted, count_clusters, run_sweeping, sweep_once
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
    with pytest.raises(SweepHalted) as err:
        sweep_once(np.array(row), L=10, w=2, vertical=True, x=5)
    assert str(err.value) == "no free site left along the sweep on line 0"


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


@pytest.mark.parametrize(("kwargs", "message"), [
    (dict(w=0), "need L >= 3 and 1 <= w with 2w + 1 < L, got L=100, w=0"),
    (dict(w=50), "need L >= 3 and 1 <= w with 2w + 1 < L, got L=100, w=50"),
    (dict(L=9, w=4), "need L >= 3 and 1 <= w with 2w + 1 < L, got L=9, w=4"),
    (dict(n_tracers=0), "n_tracers must be in 1..L² = 10000, got 0"),
    (dict(n_tracers=10001), "n_tracers must be in 1..L² = 10000, got 10001"),
    (dict(n_sweeps=-1), "n_sweeps must be non-negative, got -1"),
    (dict(record_every=-1), "record_every must be non-negative, got -1"),
])
def test_bad_parameters(kwargs, message):
    args = dict(L=100, n_tracers=10, w=2, n_sweeps=1) | kwargs
    with pytest.raises(ValueError) as err:
        run_sweeping(**args)
    assert str(err.value) == message


def test_the_edges_of_the_parameters_are_accepted():
    """w = 1, the widest band 2w + 1 = L − 1, a full grid, no sweeps; the defaults are seed 0
    and nothing recorded (positions of shape (0, N_t, 2))."""
    assert run_sweeping(L=10, n_tracers=5, w=1, n_sweeps=3).n_clusters.shape == (4,)
    assert run_sweeping(L=10, n_tracers=1, w=4, n_sweeps=3).bands.shape == (3, 2)
    full = run_sweeping(L=5, n_tracers=25, w=1, n_sweeps=0, record_every=1)
    assert full.n_clusters.tolist() == [1] and full.positions.shape == (1, 25, 2)
    plain = run_sweeping(L=20, n_tracers=30, w=2, n_sweeps=40)
    assert plain.positions.shape == (0, 30, 2) and plain.record_every == 0
    assert np.array_equal(plain.n_clusters,
                          run_sweeping(L=20, n_tracers=30, w=2, n_sweeps=40, seed=0).n_clusters)


def test_recording_every_third_sweep_keeps_those_states():
    every = run_sweeping(L=16, n_tracers=40, w=2, n_sweeps=30, seed=5, record_every=1)
    third = run_sweeping(L=16, n_tracers=40, w=2, n_sweeps=30, seed=5, record_every=3)
    assert third.positions.shape == (11, 40, 2)
    assert np.array_equal(third.positions, every.positions[::3])


# --- the SI rule, against a reference written from its statement --------------------------

def _reference_sweep(cells, L, w, vertical, x):
    """The SI rule as stated, on a set of occupied cells: on every line across the band, the
    tracers at x−w < x_t < x go to x−w−1 and those at x ≤ x_t < x+w to x+w+1, each sliding on
    (away from the band, around the torus, never into it) to the first free site; the ones
    lifted left of x are placed first. None when a tracer finds no free site."""
    occupied = {(int(a), int(b)) for a, b in cells}
    if not vertical:  # a horizontal band is the vertical one with x and y exchanged
        occupied = {(b, a) for a, b in occupied}
    after = set()
    for line in range(L):
        row = {a for a, b in occupied if b == line}
        lifted_left = [c for c in row if 0 < (x - c) % L < w]
        lifted_right = [c for c in row if (c - x) % L < w]
        stay = row - set(lifted_left) - set(lifted_right)
        band = {(x + d) % L for d in range(-w, w + 1)}
        for movers, start, step in ((lifted_left, x - w - 1, -1), (lifted_right, x + w + 1, 1)):
            for _ in movers:
                for k in range(L):
                    site = (start + step * k) % L
                    if site in band:
                        return None
                    if site not in stay:
                        stay.add(site)
                        break
        after |= {(a, line) for a in stay}
    if not vertical:
        after = {(b, a) for a, b in after}
    return after


def test_one_sweep_equals_the_rule_as_stated():
    """Random configurations from sparse to nearly full, both orientations, every band
    position, w from 1 to the largest the grid allows: the same occupied cells, tracers
    conserved, and a halt exactly when the stated rule finds no free site."""
    rng = np.random.default_rng(11)
    checked = halted = 0
    for _ in range(600):
        L = int(rng.integers(4, 14))
        w = int(rng.integers(1, (L - 2) // 2 + 1))
        assert 2 * w + 1 < L
        n = int(rng.integers(1, int(0.6 * L * L) + 1))
        sites = rng.choice(L * L, n, replace=False)
        cells = np.column_stack([sites // L, sites % L])
        vertical, x = bool(rng.integers(2)), int(rng.integers(L))
        want = _reference_sweep(cells, L, w, vertical, x)
        if want is None:
            with pytest.raises(SweepHalted):
                sweep_once(cells, L=L, w=w, vertical=vertical, x=x)
            halted += 1
            continue
        got = sweep_once(cells, L=L, w=w, vertical=vertical, x=x)
        assert len(got) == n and {tuple(c) for c in got} == want, (L, w, vertical, x)
        assert ((got >= 0) & (got < L)).all()
        checked += 1
    assert checked > 250 and halted > 50, (checked, halted)


def test_a_whole_run_replays_under_the_stated_rule():
    """Every sweep of a run (its recorded bands applied to its recorded start by the reference
    rule) lands on the occupancy the run recorded, and each cluster count equals scipy's."""
    res = run_sweeping(L=16, n_tracers=40, w=2, n_sweeps=150, seed=5, record_every=1)
    assert res.positions.shape == (151, 40, 2) and res.halted_at is None
    state = {tuple(c) for c in res.positions[0]}
    for k, (orientation, x) in enumerate(res.bands):
        state = _reference_sweep(np.array(sorted(state)), 16, 2, orientation == 0, int(x))
        assert state == {tuple(c) for c in res.positions[k + 1]}, k
        sizes = periodic_cluster_sizes(res.positions[k + 1], 16)
        assert res.n_clusters[k + 1] == len(sizes)
        assert res.mean_cluster_size[k + 1] == 40 / len(sizes)
    assert res.n_clusters[0] == len(periodic_cluster_sizes(res.positions[0], 16))


def test_bands_are_uniform_in_orientation_and_position():
    """Equal odds for vertical and horizontal, every position equally likely (χ² over the L
    positions of each orientation, 99.9 % bound)."""
    from scipy import stats

    res = run_sweeping(L=20, n_tracers=1, w=2, n_sweeps=20_000, seed=2)
    vertical = res.bands[:, 0] == 0
    assert set(np.unique(res.bands[:, 0])) == {0, 1}
    assert abs(vertical.mean() - 0.5) < 4 * 0.5 / np.sqrt(20_000)
    for side in (vertical, ~vertical):
        counts = np.bincount(res.bands[side, 1], minlength=20)
        assert len(counts) == 20
        assert stats.chisquare(counts).pvalue > 1e-3


def test_a_halted_run_keeps_what_it_did():
    """A nearly full grid halts: halted_at is the sweep that found no free site (the stated
    rule agrees), and every array stops there."""
    res = run_sweeping(L=9, n_tracers=78, w=2, n_sweeps=500, seed=1, record_every=1)
    assert res.halted_at is not None and res.halted_at < 500
    k = res.halted_at
    assert res.bands.shape == (k, 2) and res.n_clusters.shape == (k + 1,)
    assert res.positions.shape == (k + 1, 78, 2)
    # Replaying its sweeps: each one placed every tracer (the recorded states follow).
    for j, (orientation, x) in enumerate(res.bands):
        after = _reference_sweep(res.positions[j], 9, 2, orientation == 0, int(x))
        assert after == {tuple(c) for c in res.positions[j + 1]}
    records = run_sweeping(L=9, n_tracers=78, w=2, n_sweeps=500, seed=1, record_every=4)
    assert records.halted_at == k and records.positions.shape == (k // 4 + 1, 78, 2)
    assert np.array_equal(records.positions, res.positions[::4])


def test_size_limits_at_their_edges(monkeypatch):
    """The limits that keep a mistyped number from asking for gigabytes, each refused one past
    its edge with its message and accepted at it (the model itself stubbed out: only the
    checks and the arrays are under test)."""
    import filament_lab_sim.sweeping as sweeping

    def refused(message, **kwargs):
        args = dict(L=100, n_tracers=10, w=2, n_sweeps=1) | kwargs
        with pytest.raises(ValueError) as err:
            run_sweeping(**args)
        assert str(err.value) == message

    refused("L must be at most 4096 cells, got 4097", L=4097)
    refused("n_sweeps must be at most 10,000,000, got 10,000,001", n_sweeps=10_000_001)
    refused("recording 1,923,077 states of 13 tracers would hold 25,000,001 cells (at most "
            "25,000,000); record less often", n_tracers=13, n_sweeps=1_923_076,
            record_every=1)
    def stub(*args):  # no sweep done; one cluster counted at the start
        args[-1][0] = 1
        return 0, -1

    monkeypatch.setattr(sweeping, "_run", stub)
    assert run_sweeping(L=4096, n_tracers=1, w=1, n_sweeps=0).n_clusters.shape == (1,)
    assert run_sweeping(L=10, n_tracers=1, w=1, n_sweeps=10_000_000).bands.shape == (0, 2)
    monkeypatch.setattr(sweeping, "MAX_RECORDED_CELLS", 100)
    assert run_sweeping(L=10, n_tracers=10, w=1, n_sweeps=9, record_every=1).positions.shape \
        == (1, 10, 2)
    refused("recording 11 states of 10 tracers would hold 110 cells (at most 100); record less "
            "often", L=10, n_tracers=10, w=1, n_sweeps=10, record_every=1)
