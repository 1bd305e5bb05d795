import numpy as np
import pytest
from filament_lab_analysis.pipeline import TIMESERIES_COLUMNS, Pipeline
from filament_lab_bags.contract import Arena
from filament_lab_bags.frames import Frame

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
    assert s["psd"]["start"]["fit"] is None and s["psd"]["late"] is None
    assert s["left_out"]["P(s) late"] == ("the run lasts 0.4 t*; the late window needs at least "
                                          "50 t*")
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


def _smoluchowski_rows(n_tot, tau_s, t0_s, t):
    """The cluster sizes at ``t``: Smoluchowski's s_n(t) clusters of each size 1…4 (rounded),
    the rest of the mass in clusters of 5."""
    from filament_lab_analysis.growth import smoluchowski

    rows = []
    for n in range(1, 5):
        rows += [n] * int(round(smoluchowski(t, n, n_tot, tau_s, t0_s)))
    rows += [5] * ((n_tot - sum(rows)) // 5)
    return rows + [1] * (n_tot - sum(rows))


def _smoluchowski_frames(n_tot, tau_s, t0_s, times_s, d=1.0):
    """Frames of :func:`_smoluchowski_rows`, laid out as straight rows of touching tracers far
    apart."""
    frames = []
    for t in times_s:
        rows = _smoluchowski_rows(n_tot, tau_s, t0_s, t)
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
    times = np.arange(0, 40.0, 0.25)
    for frame in _smoluchowski_frames(400, 3.0, 0.4, times):
        p.push(frame)
    fit = p.summary()["smoluchowski"]
    assert fit is not None
    assert fit["tau_s"] == pytest.approx(3.0, rel=0.05)
    assert fit["k_per_s"] == pytest.approx(2 / (fit["tau_s"] * fit["n_tot"]), rel=1e-9)
    # Early times only: up to the first frame where ⟨s⟩ − 1 reaches half of s_L, ⟨s⟩ counted
    # here from the sizes laid out (400 over the number of clusters).
    half = 0.5 * p.summary()["growth"]["s_L"]
    first = next(t for t in times if 400 / len(_smoluchowski_rows(400, 3.0, 0.4, t)) - 1 >= half)
    assert 2.0 < first < 20.0 and fit["t_max_s"] == first


def _psd_pipeline():
    """80 frames, one a second, of 4 tracers: all apart in frames 0–31 except two pairs in
    24–31, one pair in 32–63, all four together from 64 on. Blocks of 8 frames start at 0, 8,
    16, …"""
    p = Pipeline(ARENA)
    beads = np.array([[2.0, 0.0], [1.0, 0.0], [0.0, 0.0]])
    apart = np.array([[-4.0, 0.0], [-2.0, 0.0], [0.0, 2.0], [2.0, 2.0]])
    pairs = np.array([[-4.0, 0.0], [-3.0, 0.0], [0.0, 2.0], [1.0, 2.0]])
    pair = np.array([[-4.0, 0.0], [-3.0, 0.0], [0.0, 2.0], [2.0, 2.0]])
    pile = np.array([[-4.0, 0.0], [-3.0, 0.0], [-3.0, 1.0], [-4.0, 1.0]])
    for k in range(80):
        tracers = pairs if 24 <= k < 32 else apart if k < 32 else pair if k < 64 else pile
        p.push(Frame(k * 10**9, tracers, beads))
    return p


def test_psd_windows_by_hand():
    """t* = 2 s: start is t ≤ 1 s (the first block, 8 frames of 4 singletons), 15 t* is
    29–31 s (the block of frames 24–31: two pairs each); the run, 79 s = 39.5 t*, is too short
    for the late window. At t* = 1.5 s it lasts 52.7 t*, and late is the last fifth, 63.2–79 s
    (the blocks from frame 64: one cluster of 4)."""
    p = _psd_pipeline()
    w = p.psd_windows(2.0)
    assert w["start"]["counts"].tolist() == [0, 32]
    assert (w["start"]["t_from_s"], w["start"]["t_to_s"]) == (0.0, 1.0)
    assert w["15 t*"]["counts"].tolist() == [0, 0, 16]
    assert (w["15 t*"]["t_from_s"], w["15 t*"]["t_to_s"]) == (29.0, 31.0)
    assert w["late"] is None
    assert p.psd_left_out(2.0) == {"late": "the run lasts 39.5 t*; the late window needs at "
                                           "least 50 t*"}
    late = _psd_pipeline().psd_windows(1.5)["late"]
    assert late["counts"].tolist() == [0, 0, 0, 0, 16]
    assert late["t_from_s"] == pytest.approx(63.2) and late["t_to_s"] == 79.0
    assert _psd_pipeline().psd_windows(79 / 50)["late"] is not None  # exactly 50 t*
    # A run shorter than 15.5 t* has no 15 t* window; without t* no window can be placed.
    short = _psd_pipeline()
    assert short.psd_windows(6.0)["15 t*"] is None and short.psd_windows(6.0)["start"][
        "t_to_s"] == 3.0
    assert set(short.psd_left_out(6.0)) == {"15 t*", "late"}
    assert short.psd_left_out(6.0)["15 t*"] == ("the run lasts 13.2 t*, not the 15.5 t* the "
                                                "window needs")
    assert short.psd_windows(79 / 15.5)["15 t*"] is not None  # exactly 15.5 t*
    assert short.psd_windows(None) == {"start": None, "15 t*": None, "late": None}
    assert set(short.psd_left_out(None)) == {"start", "15 t*", "late"}
    # A window reaching into the next block pools it too: t* = 2.1 puts 15 t* at 30.45–32.55 s
    # (frames 24–31: two pairs; 32–39: one pair and two singletons).
    assert _psd_pipeline().psd_windows(2.1)["15 t*"]["counts"].tolist() == [0, 16, 24]


def test_each_p_of_s_window_is_fitted_to_its_own_counts():
    """Two regimes of cluster sizes (mostly singles for 50 s, then larger clusters): the
    summary's fit of each window is the fit of that window's counts, and the two differ (a
    summary that fitted one window's counts everywhere passed every other test)."""
    from filament_lab_analysis.distribution import fit_power_law_cutoff

    start = [1] * 16 + [2] * 6 + [3] * 2 + [4] + [6]
    late = [1] * 4 + [2] * 2 + [3] * 2 + [4] * 3 + [5, 6, 7]

    def place(sizes: list[int]) -> np.ndarray:  # clusters in rows, 10 and 4 apart
        return np.array([[-40 + 10.0 * (k % 8) + j, -30 + 4.0 * (k // 8)]
                         for k, m in enumerate(sizes) for j in range(m)])

    arena = Arena(system="sim", arena_diameter_m=100.0, tracer_diameter_m=1.0, n_tracers=44,
                  bead_diameter_m=1.0, n_beads=3, contour_length_m=2.0)
    p = Pipeline(arena)
    line = np.array([[1.0, 0.0], [0.0, 0.0], [-1.0, 0.0]])
    for k in range(101):  # the centre crosses wall to wall every 2 s: t* = 2 s, 50 t* in all
        beads = line + [(-45.0, 0.0), (0.0, 0.0), (45.0, 0.0), (0.0, 0.0)][k % 4]
        p.push(Frame(k * 10**9, place(start if k < 50 else late), beads))
    assert p.t_star_s == 2.0 and p.t_star_reading == "passage"
    psd = p.summary()["psd"]
    assert psd["start"]["counts"] == (8 * np.bincount(start)).tolist()  # one block of 8 frames
    assert psd["late"]["counts"] == (21 * np.bincount(late)).tolist()  # frames 80–100
    fits = {}
    for window in ("start", "late"):
        fits[window] = fit_power_law_cutoff(np.array(psd[window]["counts"])).to_dict()
        assert psd[window]["fit"] == pytest.approx(fits[window], rel=1e-12), window
    assert abs(fits["start"]["gamma"] - fits["late"]["gamma"]) > 1.0
