"""The bounded (live) Pipeline: rolling windows equal a fresh computation on the window alone."""

import numpy as np
import pytest
from filament_lab_analysis.conformation import TangentCorrelation
from filament_lab_analysis.pipeline import Pipeline
from filament_lab_bags.reader import BagFrames
from support import scipy_cluster_labels


def _frames(bag):
    reader = BagFrames(bag)
    frames = list(reader)
    return reader.arena, frames


@pytest.mark.parametrize("bag", ["glide", "growth.mcap", "alone"])
def test_unbounded_window_reproduces_the_offline_pipeline(reference, bag):
    arena, frames = _frames(reference / bag)
    offline, live = Pipeline(arena), Pipeline(arena, window_frames=10**6, max_W_windows=10**6)
    for frame in frames:
        np.testing.assert_array_equal(offline.push(frame), live.push(frame))
    summary = offline.summary()
    assert (live.lp_m is None) == (summary["lp_m"] is None)
    if live.lp_m is not None:
        assert live.lp_m == pytest.approx(summary["lp_m"], rel=1e-9)
    assert live.W_m == summary["W_m"] and live.t_star_s == summary["t_star"]


def test_rolling_persistence_length_is_that_of_the_last_frames(reference):
    arena, frames = _frames(reference / "growth.mcap")
    window = 25
    live = Pipeline(arena, window_frames=window)
    for frame in frames:
        live.push(frame)
    fresh = TangentCorrelation(arena.n_beads)
    for frame in frames[-window:]:
        fresh.push(frame.beads)
    assert fresh.lp_m is not None and live.lp_m == pytest.approx(fresh.lp_m, rel=1e-9)
    everything = TangentCorrelation(arena.n_beads).compute(np.array([f.beads for f in frames]))
    assert abs(everything.lp_m - fresh.lp_m) > 1e-6 * fresh.lp_m  # the window matters


def test_rolling_cluster_counts_match_scipy_over_the_window(reference):
    arena, frames = _frames(reference / "growth.mcap")
    window = 12
    live = Pipeline(arena, window_frames=window)
    for frame in frames:
        live.push(frame)
    expected = np.zeros(arena.n_tracers + 1, dtype=np.int64)
    for frame in frames[-window:]:
        _, labels = scipy_cluster_labels(frame.tracers, 1.2 * arena.tracer_diameter_m)
        expected += np.bincount(np.bincount(labels), minlength=len(expected))
    got = live.window_size_counts
    assert np.array_equal(got, expected[: len(got)]) and not expected[len(got):].any()


def test_history_is_thinned_not_grown(reference):
    arena, frames = _frames(reference / "growth.mcap")
    live = Pipeline(arena, max_rows=16)
    for frame in frames:
        live.push(frame)
    t = live.timeseries()["t"]
    assert live.n_frames == len(frames) and 8 <= len(t) < 16
    assert t[0] == 0.0 and np.all(np.diff(t) > 0)
    step = np.diff(t)
    assert np.allclose(step, step[0])  # evenly thinned
    assert live.growth() is not None
