import numpy as np
import pytest
from analysis.pipeline import TIMESERIES_COLUMNS, Pipeline
from bags.contract import Arena
from bags.frames import Frame

ARENA = Arena(system="sim", arena_diameter_m=10.0, tracer_diameter_m=1.0, n_tracers=4,
              bead_diameter_m=1.0, n_beads=3, contour_length_m=2.0)


def test_exact_rows():
    p = Pipeline(ARENA)
    tracers = np.array([[3.0, 4.0], [4.0, 4.0], [0.0, -1.0], [-2.0, 0.0]])
    beads = np.array([[2.0, 0.0], [1.0, 0.0], [0.0, 0.0]])
    p.push(Frame(10**9, tracers, beads))
    p.push(Frame(3 * 10**9, tracers, beads + [1.0, 0.0]))
    ts = p.timeseries()
    assert set(ts) == set(TIMESERIES_COLUMNS)
    assert ts["t"].tolist() == [0.0, 2.0]
    assert ts["n_clusters"].tolist() == [3.0, 3.0]
    assert ts["mean_cluster_size"][0] == pytest.approx(4 / 3)
    assert ts["mean_radius_m"][0] == pytest.approx((5 + np.hypot(4, 4) + 1 + 2) / 4)
    assert ts["n_s1"][0] == 2 and ts["n_s2"][0] == 1 and ts["max_cluster_size"][0] == 2
    assert ts["com_x_m"].tolist() == [1.0, 2.0]
    summary = p.summary()
    assert summary["t_star"] == pytest.approx(10.0 / 0.5)
    assert summary["lp_m"] is None and summary["lc_m"] == 2.0
    assert summary["s_L"] is None  # a flat ⟨s⟩ has no growth to fit


def test_non_finite_positions_are_dropped_and_counted():
    p = Pipeline(ARENA)
    tracers = np.array([[0.0, 0.0], [np.nan, 1.0], [5.0, 5.0], [1.0, 0.0]])
    p.push(Frame(0, tracers, np.zeros((3, 2))))
    assert p.timeseries()["n_tracers"][0] == 3 and p.dropped_nonfinite == 1


def test_zero_tracers():
    p = Pipeline(Arena(**{**ARENA.to_dict(), "n_tracers": 0}))
    for k in range(5):
        p.push(Frame(k * 10**9, np.zeros((0, 2)), np.array([[k, 0.0], [k - 1, 0], [k - 2, 0]])))
    s = p.summary()
    assert s["t_star"] == pytest.approx(10.0) and s["s_L"] is None
    assert s["psd"]["late"]["fit"] is None
    assert np.isnan(p.timeseries()["mean_cluster_size"]).all()


def test_mean_radius_references_by_hand():
    """⟨r⟩ at the start and end of the run, and the two references of the summary: the uniform
    disc's 2R/3 and the centralised pile's d_p √N_t / 3 (README)."""
    p = Pipeline(ARENA)
    beads = np.array([[2.0, 0.0], [1.0, 0.0], [0.0, 0.0]])
    first = np.array([[3.0, 4.0], [0.0, 1.0], [0.0, -2.0], [-4.0, 0.0]])
    last = np.array([[0.0, 0.5], [0.5, 0.0], [0.0, -0.5], [-0.5, 0.0]])
    p.push(Frame(0, first, beads))
    p.push(Frame(10**9, last, beads + 0.1))
    summary = p.summary()
    assert summary["mean_radius_start_m"] == pytest.approx((5 + 1 + 2 + 4) / 4)
    assert summary["mean_radius_end_m"] == pytest.approx(0.5)
    assert summary["r_uniform_m"] == pytest.approx(2 / 3 * 5.0)
    assert summary["r_centralised_m"] == pytest.approx(1.0 * np.sqrt(4) / 3)


def _smoluchowski_frames(n_tot, tau_s, t0_s, times_s, d=1.0):
    """Frames whose clusters of sizes 1…4 number Smoluchowski's s_n(t) (rounded), laid out as
    straight rows of touching tracers far apart; the rest of the mass in one cluster of 5."""
    from analysis.growth import smoluchowski

    frames = []
    for t in times_s:
        rows = []
        for n in range(1, 5):
            rows += [n] * int(round(smoluchowski(t, n, n_tot, tau_s, t0_s)))
        rows += [5] * ((n_tot - sum(rows)) // 5)
        spare = n_tot - sum(rows)
        rows += [1] * spare
        points = []
        for c, size in enumerate(rows):
            anchor = np.array([(c % 30) * 8.0, (c // 30) * 3.0])
            points += [anchor + [i * 0.9 * d, 0.0] for i in range(size)]
        xy = np.array(points) - [120.0, 30.0]
        frames.append(Frame(int(round(t * 1e9)), xy, np.array([[0.0, 40.0], [1.0, 40.0]])))
    return frames


def test_smoluchowski_fit_of_the_summary_recovers_the_kernel():
    """The summary's `smoluchowski` on frames whose counts follow the constant-kernel solution
    (N_tot = 400, τ_s = 3 s, t0 = 0.4 s): τ_s within 5 %, k = 2/(τ_s N_tot)."""
    arena = Arena(system="sim", arena_diameter_m=300.0, tracer_diameter_m=1.0, n_tracers=400,
                  bead_diameter_m=1.0, n_beads=2, contour_length_m=1.0)
    p = Pipeline(arena)
    for frame in _smoluchowski_frames(400, 3.0, 0.4, np.arange(0, 40.0, 0.25)):
        p.push(frame)
    fit = p.summary()["smoluchowski"]
    assert fit is not None
    assert fit["tau_s"] == pytest.approx(3.0, rel=0.05)
    assert fit["k_per_s"] == pytest.approx(2 / (fit["tau_s"] * fit["n_tot"]), rel=1e-9)
    assert fit["t_max_s"] < 40.0  # early times only
