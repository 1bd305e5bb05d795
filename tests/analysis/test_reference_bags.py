"""`filament-lab reprocess` end to end on the reference recordings, against their known answers."""

import csv
import importlib.util
import json

import pytest
from support import REFERENCE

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
    for path in REFERENCE.rglob("*.mcap"):
        assert path.stat().st_size < 2e6


def test_outputs_follow_the_design(reprocessed):
    for summary, rows, target in reprocessed.values():
        assert DESIGN_KEYS <= set(summary)
        assert DESIGN_COLUMNS <= set(rows[0])
        assert rows[0]["t"] == "0"
        for png in ("cluster_size_distribution", "mean_cluster_size", "mean_radius",
                    "sweep_width", "tangent_correlation", "smoluchowski"):
            assert (target / f"{png}.png").stat().st_size > 2000
        assert "summary.json" in (target / "report.html").read_text()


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
    assert summary["t_star"] == pytest.approx(known["t_star"], rel=1e-9)
    assert summary["tau_over_t_star"] == pytest.approx(1 / summary["k_eff"] / summary["t_star"])
    assert summary["psd"]["late"]["fit"] is None or summary["psd"]["late"]["t_from_s"] > 0


def test_filament_alone(reprocessed):
    summary, rows, _ = reprocessed["alone"]
    known = KNOWN["alone"]
    assert summary["n_tracers"] == 0 and rows[0]["mean_cluster_size"] == ""
    assert summary["t_star"] == pytest.approx(known["t_star"], rel=1e-9)
    assert summary["W_m"] == pytest.approx(known["W_m"], abs=2 * 0.02 / 16)
    assert summary["s_L"] is None and summary["k_eff"] is None
