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
