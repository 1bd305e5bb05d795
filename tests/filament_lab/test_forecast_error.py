"""The forecast's leave-one-out scoring (filament_lab.forecast_error) on an exact case: runs
that lie exactly on a power law of ⟨s̃⟩_L, with saturating series, are forecast exactly by the
curve; a run's other seeds are held out with it; the baseline is the others' mean."""

from __future__ import annotations

import numpy as np
import pytest
from filament_lab.forecast_error import ELAPSED_T_STAR, HeldOut, score, summarise


def _run(k, w_over_d, point=None):
    s_l = 600 * 0.07 * w_over_d**0.6  # ⟨s̃⟩_L = 0.07 (W/D)^0.6
    t = np.arange(0.0, 8000.0, 2.0)
    rng = np.random.default_rng(k)
    size = 1 + s_l * -np.expm1(-t / 1500) + rng.normal(0, 0.01, len(t))
    d = 0.05
    ends = np.arange(60.0, 8000.0, 30.0)  # first window closed after 60 s
    return HeldOut(name=f"r{k}", s_L=s_l, point=point or f"p{k}", W_over_D=w_over_d,
                   n_tracers=600,
                   arena_diameter_m=d, t_star_s=100.0,
                   widths_m=np.full(len(ends), w_over_d * d), ends_s=ends, t_s=t,
                   mean_size=size)


def test_runs_on_the_curve_are_forecast_exactly_from_their_first_window():
    runs = [_run(k, w) for k, w in enumerate((0.05, 0.08, 0.1, 0.13, 0.16))]
    rows = score(runs)
    assert {r["run"] for r in rows} == {r.name for r in runs}
    # 8 000 s = 80 t*: the elapsed times up to 50 t* are scored.
    assert sorted({r["t_over_t_star"] for r in rows}) == [x for x in ELAPSED_T_STAR if x <= 80]
    for row in rows:
        if row["t_over_t_star"] == 0.5:  # 50 s: no window closed, W unknown
            assert row["W_over_D_so_far"] is None and row["curve"] is None
            continue
        if row["run"] in ("r0", "r4"):  # outside the other runs' W/D: the curve is not read
            assert row["curve"] is None
            continue
        assert row["curve_rel_err"] == pytest.approx(0, abs=1e-9), row
        assert row["forecast_rel_err"] == pytest.approx(0, abs=1e-3), row
    table = summarise(rows)
    assert [line["n_runs"] for line in table] == [5] * len(table)
    assert table[-1]["curve_median"] == pytest.approx(0, abs=1e-9)
    assert table[-1]["curve_n"] == 3
    # the level reached early is far below the end state
    assert table[1]["current_median"] > 0.9
    assert score(runs[:3]) == []  # the curve needs three runs besides the one held out
    # the baseline: the other four runs' mean ⟨s̃⟩_L times N_t, by hand
    row = next(r for r in rows if r["run"] == "r0")
    assert row["baseline"] == pytest.approx(np.mean([r.s_L for r in runs[1:]]), rel=1e-12)


def test_each_run_is_scored_by_a_curve_fitted_without_it():
    runs = [_run(k, w) for k, w in enumerate((0.05, 0.08, 0.1, 0.13, 0.16))]
    off = _run(9, 0.12)
    off = HeldOut(**{**off.__dict__, "name": "off", "s_L": 2 * off.s_L})  # twice the curve's
    rows = [r for r in score([*runs, off]) if r["run"] == "off" and r["curve"] is not None]
    on_curve = 600 * 0.07 * 0.12**0.6
    assert rows and all(r["curve"] == pytest.approx(on_curve, rel=1e-9) for r in rows)
    assert all(r["curve_rel_err"] == pytest.approx(-0.5, rel=1e-9) for r in rows)


def test_a_runs_other_seeds_are_held_out_with_it():
    """Two seeds of one point far off the curve: held out alone, each would be vouched for by
    its sibling and the curve bent toward it; held out together, the curve is the other
    points' exactly."""
    runs = [_run(k, w) for k, w in enumerate((0.05, 0.08, 0.1, 0.13, 0.16))]
    twins = []
    for k in (20, 21):
        twin = _run(k, 0.12, point="twin")
        twins.append(HeldOut(**{**twin.__dict__, "s_L": 3 * twin.s_L}))
    rows = [r for r in score([*runs, *twins]) if r["run"] in ("r20", "r21")
            and r["curve"] is not None]
    assert rows and all(r["curve"] == pytest.approx(600 * 0.07 * 0.12**0.6, rel=1e-9)
                        for r in rows)
