"""The fits and the histogram analysis_node publishes live, against ``reprocess`` of the same
bag and against scipy's clustering of its frames.

growth.mcap (bags/reference) grows to a saturated plateau, so the live /analysis/s_L and
/analysis/k_eff_per_s exist; replay → analysis_node → recorder, then the recording is read with
rosbags. The live cluster-size histogram is P(s) pooled over the node's rolling window of
frames; its truth is scipy's cKDTree clustering of the same frames read from the bag.
"""

from __future__ import annotations

import json
import time

import numpy as np
import pytest
from filament_lab_bags.reader import BagFrames
from ros_graph import Graph
from support import read_with_rosbags, reprocessed, scipy_cluster_labels

pytest.importorskip("rclpy")

WINDOW = 50
WANTED = ["/analysis/s_L", "/analysis/k_eff_per_s", "/analysis/s_L_forecast",
          "/analysis/cluster_size_histogram",
          "/analysis/summary", "/analysis/mean_cluster_size"]


@pytest.fixture(scope="module")
def live(reference, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("live_fits")
    bag = reference / "growth.mcap"
    recorded = tmp / "analysis_bag"
    with Graph(tmp) as graph:
        graph.start("recorder", "recorder", output=recorded, discovery_period_s=0.2,
                    topics=WANTED)
        graph.start("analysis", "analysis_node", reliable=True, queue_depth=1000,
                    window_frames=WINDOW, refresh_period_s=0.2)
        assert graph.wait_for_subscribers(WANTED), graph.log("recorder")
        graph.start("replay", "replay", bag=bag, rate=20.0, wait_for_subscribers=1)
        assert graph.wait("replay", timeout=60) == 0, graph.log("replay")
        time.sleep(1.5)  # the refresh after the last frame
        assert graph.stop("analysis") == 0, graph.log("analysis")
        assert graph.stop("recorder") == 0, graph.log("recorder")
    _, _, messages = read_with_rosbags(recorded)
    rows, summary = reprocessed(bag, tmp / "offline")
    return messages, rows, summary, bag


def test_live_growth_fit_equals_reprocess(live):
    messages, rows, summary, _ = live
    assert len(messages["/analysis/mean_cluster_size"]) == len(rows) == 240
    assert summary["growth"]["saturated"] and summary["s_L"] > 4
    assert messages["/analysis/s_L"][-1].data == pytest.approx(summary["s_L"], rel=1e-9)
    assert messages["/analysis/k_eff_per_s"][-1].data == pytest.approx(summary["k_eff"],
                                                                       rel=1e-9)
    live_summary = json.loads(messages["/analysis/summary"][-1].data)
    fit, offline = live_summary["growth"], summary["growth"]
    assert fit["saturated"] and fit["reason"] is None
    for key in ("s_L", "s_L_err", "k_eff", "k_eff_err", "s_0", "k_T", "late_rise"):
        assert fit[key] == pytest.approx(offline[key], rel=1e-9, abs=1e-12), key
    assert live_summary["s_norm_L"] == pytest.approx(summary["s_norm_L"], rel=1e-9)
    # The forecast of the end state: the packaged master curve and, once saturated, the fit.
    assert messages["/analysis/s_L_forecast"][-1].data == pytest.approx(
        summary["s_L_forecast"], rel=1e-9)
    # W/D = 0.05 lies below the packaged curve's range: the curve is not read there, and the
    # forecast is the saturated fit alone, live as offline.
    assert live_summary["forecast"]["source"] == summary["forecast"]["source"] == "⟨s⟩(t)"
    assert summary["s_L_forecast_low"] < summary["s_L_forecast"] < summary["s_L_forecast_high"]
    # One record, one set of names: every field of the live summary is summary.json's.
    from filament_lab_analysis.summary import RunSummary

    live_record, offline_record = (RunSummary.from_dict(d) for d in (live_summary, summary))
    assert set(RunSummary.names()) <= set(live_summary) & set(summary)
    windowed = {"lp_m", "lp_over_lc"}  # live ℓ_p is over the node's rolling window_frames
    for key in set(RunSummary.names()) - windowed:
        a, b = getattr(live_record, key), getattr(offline_record, key)
        assert a == (pytest.approx(b, rel=1e-9) if isinstance(b, float) else b), key
    # Before saturation nothing is published: the first s_L comes after the ⟨s⟩ rise.
    first_fit_frames = json.loads(next(
        m.data for m in messages["/analysis/summary"] if json.loads(m.data)["s_L"] is not None
    ))["n_frames"]
    assert first_fit_frames > 60


def test_live_histogram_is_p_of_s_over_the_window(live):
    messages, _, _, bag = live
    reader = BagFrames(bag)
    frames = list(reader)
    link = reader.arena.tracer_diameter_m * 1.2
    histograms = [list(m.data) for m in messages["/analysis/cluster_size_histogram"]]
    assert len(histograms) == len(frames)
    for k in (10, WINDOW - 1, 120, len(frames) - 1):
        counts: dict[int, int] = {}
        for frame in frames[max(0, k - WINDOW + 1): k + 1]:
            _, labels = scipy_cluster_labels(frame.tracers, link)
            for size in np.bincount(labels):
                counts[int(size)] = counts.get(int(size), 0) + 1
        total = sum(counts.values())
        expected = [counts.get(s, 0) / total for s in range(1, max(counts) + 1)]
        assert histograms[k] == pytest.approx(expected, abs=1e-12), k
