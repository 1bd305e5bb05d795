"""`filament-lab reprocess` end to end on the reference recordings, against their known answers."""

import csv
import html
import importlib.util
import json
import math

import pytest
from support import REFERENCE, assert_a_drawn_figure

spec = importlib.util.spec_from_file_location("make_reference", REFERENCE / "make_reference.py")
make_reference = importlib.util.module_from_spec(spec)
spec.loader.exec_module(make_reference)
KNOWN = make_reference.KNOWN

DESIGN_KEYS = {"s_L", "k_eff", "t_star", "lp_m", "lc_m", "lp_over_lc", "W_m", "W_over_D",
               "s_norm_L"}
DESIGN_COLUMNS = {"t", "n_tracers", "n_clusters", "mean_cluster_size", "mean_radius_m"}


@pytest.fixture(scope="module")
def reprocessed(tmp_path_factory):
    from support import run_cli

    out = {}
    for name in KNOWN:
        target = tmp_path_factory.mktemp("rep") / name
        proc = run_cli("reprocess", REFERENCE / name, "--out", target)
        assert proc.returncode == 0, proc.stderr
        rows = list(csv.DictReader((target / "timeseries.csv").open()))
        out[name] = (json.loads((target / "summary.json").read_text()), rows, target)
    return out


def test_reference_bags_are_small():
    """The README: each reference bag under 200 kB (a bag directory counted whole)."""
    for name in KNOWN:
        path = REFERENCE / name
        files = [path] if path.is_file() else [p for p in path.rglob("*") if p.is_file()]
        assert sum(f.stat().st_size for f in files) < 200e3, name


def test_outputs_follow_the_design(reprocessed):
    for summary, rows, target in reprocessed.values():
        assert DESIGN_KEYS <= set(summary)
        assert DESIGN_COLUMNS <= set(rows[0])
        assert rows[0]["t"] == "0"
        drawn = _what_each_figure_draws(summary, rows)
        for png in ("cluster_size_distribution", "mean_cluster_size", "mean_radius",
                    "sweep_width", "tangent_correlation", "smoluchowski"):
            assert_a_drawn_figure(target / f"{png}.png", **drawn.get(png, {}))
        page = (target / "report.html").read_text()
        assert "summary.json" in page and "<th>unit</th>" in page
        assert "<tr><th>k_eff</th>" in page and "<td>1/s</td>" in page
        for reason in summary["left_out"].values():
            assert html.escape(reason) in page
        for warning in summary["warnings"]:
            assert html.escape(warning) in page
        if summary["s_L_forecast_low"] is not None:
            assert f"(95 %: {summary['s_L_forecast_low']:.3g} … " in page


def _what_each_figure_draws(summary: dict, rows: list[dict]) -> dict[str, dict]:
    """The data each report figure must show, from the summary and the time series: ⟨s⟩ and
    ⟨r⟩ (C0) across the time axis, the tangent correlation's points (C0), the last P(s)
    window with counts (start C0, 15 t* C1, late C3), the W histogram (C2), Smoluchowski's
    s_1…s_4 (C1…C4)."""
    drawn: dict[str, dict] = {}
    if any(r["mean_cluster_size"] for r in rows):
        drawn["mean_cluster_size"] = drawn["mean_radius"] = {"data": ("C0",), "spanning": 0.6}
    windows = [name for name, w in summary["psd"].items() if w and sum(w["counts"])]
    colours = dict(zip(summary["psd"], ("C0", "C1", "C3")))
    if windows:  # drawn in order, so the last window's points lie on top of equal ones
        drawn["cluster_size_distribution"] = {"data": (colours[windows[-1]],)}
    if summary["n_beads"] > 2:
        drawn["tangent_correlation"] = {"data": ("C0",), "spanning": 0.3}
    if summary["W_m"] is not None:
        drawn["sweep_width"] = {"data": ("C2",)}
    if summary["smoluchowski"] is not None:
        drawn["smoluchowski"] = {"data": ("C1", "C2", "C3", "C4")}
    return drawn


def test_glide(reprocessed):
    summary, rows, _ = reprocessed["glide"]
    known = KNOWN["glide"]
    assert {float(r["n_clusters"]) for r in rows} == {known["n_clusters"]}
    assert {float(r["mean_cluster_size"]) for r in rows} == {known["mean_cluster_size"]}
    assert summary["t_star"] == pytest.approx(known["t_star"], rel=1e-9)
    assert summary["W_m"] == pytest.approx(known["W_m"], abs=known["W_m"] / 16)
    assert summary["lc_m"] == pytest.approx(known["lc_m"])
    assert summary["lp_m"] is None and summary["lp_over_lc"] is None  # a rigid rod
    assert summary["s_L"] is None and summary["s_norm_L"] is None  # nothing grows


def test_growth(reprocessed):
    summary, _, _ = reprocessed["growth.mcap"]
    known = KNOWN["growth.mcap"]
    assert summary["s_L"] == pytest.approx(known["s_L"], rel=0.05)
    assert summary["k_eff"] == pytest.approx(known["k_eff"], rel=0.08)
    assert summary["s_norm_L"] == pytest.approx(known["s_norm_L"], rel=0.05)
    assert summary["lp_m"] == pytest.approx(known["lp_m"], rel=0.12)
    assert summary["lp_kappa_m"] == pytest.approx(summary["lp_m"] / 2)
    assert summary["t_star"] == pytest.approx(known["t_star"], rel=4e-3)  # D / ωr
    assert summary["t_star_resolved"]
    assert summary["tau_over_t_star"] == pytest.approx(1 / summary["k_eff"] / summary["t_star"])
    # The P(s) windows of docs/analysis.md: start = [0, t*/2]; 15 t* and late null, the run
    # (23.9 s) being shorter than 15.5 t* and than 50 t*, each left out with its reason.
    psd, duration = summary["psd"], 23.9
    assert (psd["start"]["t_from_s"], psd["start"]["t_to_s"]) == pytest.approx(
        (0.0, summary["t_star"] / 2), rel=1e-9)
    assert psd["15 t*"] is None and psd["late"] is None
    span = f"{duration / summary['t_star']:.3g} t*"
    assert summary["left_out"]["P(s) late"] == (f"the run lasts {span}; the late window needs "
                                                "at least 50 t*")
    # The start window holds the clusters the bag was written with, frame by frame (the
    # generator's own cluster sizes, not the analysis): within t*/2 < 1/k they reach size 3, too
    # few sizes for the fit of P(s), which is null rather than a fit of three points.
    g, fps = make_reference.GROWTH, make_reference.FPS
    expected = [0] * (g["n_tracers"] + 1)
    for k in range(g["frames"]):  # counts pool in blocks of 8 frames; one overlapping counts
        if k // 8 * 8 / fps <= psd["start"]["t_to_s"]:
            target = 1 + g["s_L"] * (1 - math.exp(-g["k_per_s"] * k / fps))
            for size in make_reference._equal_clusters(g["n_tracers"], target):
                expected[size] += 1
    assert psd["start"]["counts"] == expected[:len(psd["start"]["counts"])]
    assert not any(expected[len(psd["start"]["counts"]):])
    assert psd["start"]["fit"] is None


def test_filament_alone(reprocessed):
    summary, rows, _ = reprocessed["alone"]
    known = KNOWN["alone"]
    assert summary["n_tracers"] == 0 and rows[0]["mean_cluster_size"] == ""
    assert summary["t_star"] == pytest.approx(known["t_star"], rel=5e-3)  # D / ωr
    assert summary["W_m"] == pytest.approx(known["W_m"], abs=2 * 0.02 / 16)
    assert summary["s_L"] is None and summary["k_eff"] is None
