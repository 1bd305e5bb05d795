"""`filament-lab figures`: every fitted number on an exact hand case, seeds grouped into points,
Table S2 per system, the sweeping model against W², the committed figures and claims
reproduced from the committed sweeps, bad input."""

import json
import shutil
from pathlib import Path

import cv2
import numpy as np
import pytest
from filament_lab.figures import figures
from support import assert_one_line_error

ROOT = Path(__file__).parents[2]
PNGS = ("fig3_s_norm_vs_lp.png", "tau_over_t_star.png", "fig4_master_curve.png",
        "collapse_n_tracers.png", "mean_radius.png", "psd_windows.png")


def _counts(gamma, cutoff=10.0, scale=1e9):
    sizes = np.arange(60)
    pdf = np.where(sizes > 0, np.maximum(sizes, 1.0) ** -gamma * np.exp(-sizes / cutoff), 0)
    return [int(c) for c in np.round(scale * pdf)]


def _report(folder, *, W_over_D, s_L, lp_over_lc, n_beads, counts, saturated=True,
            system="sim", n_tracers=600, fit=None):
    folder.mkdir(parents=True)
    D = 0.05
    summary = {"system": system, "n_frames": 100, "duration_s": 10000.0,
               "n_tracers": n_tracers, "n_beads": n_beads, "arena_diameter_m": D,
               "lc_m": (n_beads - 1) * 1e-3, "s_L": s_L if saturated else None,
               "s_L_err": 0.01 * s_L, "s_norm_L": s_L / n_tracers if saturated else None,
               "saturated": saturated, "growth": {"saturated": saturated, "s_L": s_L},
               "t_star": 100.0, "t_star_reading": "passage", "t_star_passage": 100.0,
               "tau_over_t_star": 30.0 if saturated else None,
               "lp_over_lc": lp_over_lc, "W_m": W_over_D * D, "W_over_D": W_over_D,
               "mean_radius_start_m": 0.016, "mean_radius_end_m": 0.015,
               "link_factor": 1.2,
               "psd": {w: {"t_from_s": a, "t_to_s": b, "counts": counts, "fit": fit}
                       for w, a, b in (("start", 0, 50), ("15 t*", 1450, 1550),
                                       ("late", 800, 1000))}}
    (folder / "summary.json").write_text(json.dumps(summary))


def test_exact_master_curve_in_the_papers_quantity(tmp_path):
    """⟨s̃⟩_L = s_L / N_t = 0.5 (W/D)^1.5 exactly, at N_t = 600 and 300 (the collapse): the
    exponent and prefactor come back exactly, both intervals collapse onto them, and the
    curve of s_L alone (two N_t) does not."""
    for k, x in enumerate((0.05, 0.08, 0.12, 0.2, 0.3)):
        nt = (600, 300)[k % 2]
        _report(tmp_path / "in" / f"r{k}", W_over_D=x, s_L=nt * 0.5 * x**1.5,
                lp_over_lc=0.1 * (k + 1), n_beads=(9, 37)[k % 2], counts=_counts(2.0),
                n_tracers=nt)
    _report(tmp_path / "in" / "open", W_over_D=0.1, s_L=50.0, lp_over_lc=0.3, n_beads=18,
            counts=_counts(2.0), saturated=False)  # not saturated: never fitted
    result = figures(sorted((tmp_path / "in").iterdir()), tmp_path / "out")
    master = result["master_curve"]
    assert master["quantity"] == "s_norm_L" and master["n_runs"] == 5
    assert master["W_exponent"] == pytest.approx(1.5, abs=1e-9)
    assert master["prefactor"] == pytest.approx(0.5, rel=1e-9)
    assert master["W_exponent_ci95"] == pytest.approx([1.5, 1.5], abs=1e-6)
    assert master["W_exponent_ci95_bootstrap"] == pytest.approx([1.5, 1.5], abs=1e-6)
    assert master["s_L"]["r2"] < 0.99  # s_L itself carries the two N_t
    curve = json.loads((tmp_path / "out" / "master_curve.json").read_text())
    assert curve["quantity"] == "s_norm_L" and curve["exponent"] == pytest.approx(1.5)
    left = {r["name"]: r["reason"] for r in result["left_out"]}
    assert list(left) == ["open"] and "not saturated" in left["open"]
    for name in PNGS:
        image = cv2.imread(str(tmp_path / "out" / name))
        assert image is not None and image.std() > 5, name  # decodes, and is not blank
    claims = (tmp_path / "out" / "claims.md").read_text()
    assert "⟨s̃⟩_L ∝ (W/D)^1.50" in claims


def test_table_s2_keeps_each_system_in_its_own_row(tmp_path):
    """Two systems with different P(s): simulation γ = 2, robots γ = 3 (exact counts). Each
    row is its own system's exponent; pooling every system into each row would give neither."""
    for k in range(3):
        _report(tmp_path / "in" / f"s{k}", W_over_D=0.1 + 0.02 * k, s_L=10.0 + k,
                lp_over_lc=0.2, n_beads=37, counts=_counts(2.0),
                fit={"gamma": 2.0 + 0.1 * k, "inv_s_star": 0.1})
        _report(tmp_path / "in" / f"b{k}", W_over_D=0.1 + 0.02 * k, s_L=10.0 + k,
                lp_over_lc=0.2, n_beads=14, counts=_counts(3.0), system="robot",
                fit={"gamma": 3.0, "inv_s_star": 0.1})
    result = figures(sorted((tmp_path / "in").iterdir()), tmp_path / "out")
    table = result["table_s2"]
    assert set(table) == {"sim link_factor=1.2", "robot link_factor=1.2"}
    for window in ("start", "15 t*", "late"):
        sim, robot = table["sim link_factor=1.2"][window], table["robot link_factor=1.2"][window]
        assert sim["pooled"]["exponent"] == pytest.approx(-2.0, abs=1e-6)
        assert robot["pooled"]["exponent"] == pytest.approx(-3.0, abs=1e-6)
        assert sim["pooled"]["inv_s_star"] == pytest.approx(0.1, abs=1e-7)
        # the per-run fits: −2.0, −2.1, −2.2 → mean −2.1, sd 0.1
        assert sim["per_run"]["mean"] == pytest.approx(-2.1) and sim["per_run"]["n"] == 3
        assert sim["per_run"]["sd"] == pytest.approx(0.1)
        assert robot["per_run"]["mean"] == pytest.approx(-3.0)
    md = (tmp_path / "out" / "table_s2.md").read_text()
    assert "| sim link_factor=1.2 | -2.10 ± 0.10 (3) [-2.00] |" in md


def test_the_sweeping_model_exponent_under_each_w_convention(tmp_path):
    """A sweep table of the sweeping model with ⟨s̃⟩_L = 0.2 (W/L)² exactly for W = 2w + 1:
    that convention gives 2 exactly; W = 2w − 1 and W = w give other exponents, and seeds
    of one w are one point of the bootstrap."""
    sweep = tmp_path / "toy"
    sweep.mkdir()
    rows = ["name,w,seed,system,s_L,s_norm_L,saturated,t_star,W_m,W_over_D,n_frames"]
    for w in (1, 2, 3, 5, 8):
        for seed in (0, 1):
            s_norm = 0.2 * ((2 * w + 1) / 100) ** 2
            rows.append(f"w={w}_seed={seed},{w},{seed},toy,{800 * s_norm},{s_norm},True,1.0,"
                        f"{2 * w + 1},{(2 * w + 1) / 100},3001")
    (sweep / "sweep.csv").write_text("\n".join(rows) + "\n")
    (sweep / "sweep.json").write_text(json.dumps({"config": {"grid": {"w": [1, 2, 3, 5, 8]}}}))
    model = figures([sweep], tmp_path / "out")["sweeping_model"]
    assert model["W_exponent"] == pytest.approx(2.0, abs=1e-9)
    assert model["W_exponent_ci95_bootstrap"] == pytest.approx([2.0, 2.0], abs=1e-9)
    conventions = model["conventions"]
    assert conventions["W=2w+1"]["n_points"] == 5 and conventions["W=2w+1"]["n"] == 10
    assert conventions["W=w"]["exponent"] < 1.9 and conventions["W=2w-1"]["exponent"] < 1.6
    assert conventions["W=2w+1, w>=2"]["exponent"] == pytest.approx(2.0, abs=1e-9)


def test_the_committed_sweeping_model_against_the_w_squared_argument(tmp_path):
    """The committed sweeping-model sweep (L = 100, N_t = 800): ⟨s̃⟩_L against W/L near the
    paper's W² in the paper's quantity (the issue measured about 2.0 on it)."""
    result = figures([ROOT / "sweeps" / "sweeping"], tmp_path / "out")
    model = result["sweeping_model"]
    assert model["n_runs"] >= 10 and 1.8 < model["W_exponent"] < 2.2
    assert result["master_curve"] is None  # no filament data among the inputs


def _committed():
    return json.loads((ROOT / "sweeps" / "figures" / "figures.json").read_text())


def test_the_committed_figures_and_claims_are_reproduced(tmp_path, monkeypatch):
    """sweeps/figures was made by `filament-lab figures` from the committed sweeps (its
    figures.json names them); made again now, every number and claims.md are the same. A
    fault committed together with regenerated figures passes this test: the hand cases above
    are what pin each number."""
    expected = _committed()
    monkeypatch.chdir(ROOT)
    result = figures([Path(p) for p in expected["inputs"]], tmp_path / "out",
                     kinematics=[Path(p) for p in expected.get("kinematics", [])] or None,
                     readings=Path(expected["readings"]) if expected.get("readings") else None)
    # Fits (LAPACK) on another CPU round differently (~1e-14), and the forecast's scores come
    # from iterations that stop at a relative change of 1.5e-8: another CPU's rounding moves
    # those by ~1e-9. Everything else, names, counts and nulls, is equal.
    forecast, expected_forecast = result.pop("forecast_error"), expected.pop("forecast_error")
    _assert_close(forecast, expected_forecast, rel=1e-6, at="forecast_error")
    _assert_close(result, expected, rel=1e-9, at="figures.json")
    committed = ROOT / "sweeps" / "figures"
    for name in (*PNGS, "table_s2.csv", "table_s2.md", "forecast_error.csv", "claims.md"):
        assert (committed / name).is_file(), name
    for name in ("table_s2.md", "claims.md"):
        assert (tmp_path / "out" / name).read_text() == (committed / name).read_text(), name


def _assert_close(found, expected, *, rel: float, at: str) -> None:
    """Equal structure and non-float values; floats to ``rel``."""
    if isinstance(expected, dict):
        assert isinstance(found, dict) and found.keys() == expected.keys(), at
        for key in expected:
            _assert_close(found[key], expected[key], rel=rel, at=f"{at}.{key}")
    elif isinstance(expected, list):
        assert isinstance(found, list) and len(found) == len(expected), at
        for i, (a, b) in enumerate(zip(found, expected)):
            _assert_close(a, b, rel=rel, at=f"{at}[{i}]")
    elif isinstance(expected, float) and not isinstance(found, bool):
        assert isinstance(found, (int, float)), at
        assert found == pytest.approx(expected, rel=rel, abs=1e-12), at
    else:
        assert found == expected and type(found) is type(expected), at


def test_the_packaged_master_curve_is_the_committed_figures():
    """analysis_node and reprocess forecast from the curve the committed figures fitted."""
    data = ROOT / "analysis" / "filament_lab_analysis" / "data"
    packaged = json.loads((data / "master_curve.json").read_text())
    committed = json.loads((ROOT / "sweeps" / "figures" / "master_curve.json").read_text())
    assert packaged == committed and packaged["quantity"] == "s_norm_L"


def test_a_bag_is_reprocessed_on_the_way(tmp_path, reference):
    result = figures([reference / "glide"], tmp_path / "out")
    assert [r["name"] for r in result["runs"]] == ["glide"]


def test_bad_inputs_are_one_line(cli_here, tmp_path):
    (tmp_path / "empty").mkdir()
    proc = cli_here("figures", tmp_path / "empty", "--out", tmp_path / "out")
    assert_one_line_error(proc, "not a sweep folder (sweep.csv), a report folder")
    proc = cli_here("figures", tmp_path / "nothing", "--out", tmp_path / "out")
    assert_one_line_error(proc, "no such file or directory")
    (tmp_path / "out").mkdir()
    proc = cli_here("figures", ROOT / "sweeps" / "sweeping", "--out", tmp_path / "out")
    assert_one_line_error(proc, "exists; pass --force")
    proc = cli_here("figures", ROOT / "sweeps" / "sweeping", "--out", tmp_path / "o2", "--run",
                    "zz")
    assert_one_line_error(proc, "--run zz: no such run")
    assert not (tmp_path / "o2").exists()


def test_figures_never_replace_their_inputs_and_refuse_damaged_ones(cli_here, tmp_path):
    sweep = tmp_path / "sw"
    shutil.copytree(ROOT / "sweeps" / "sweeping", sweep)
    proc = cli_here("figures", sweep, "--out", sweep, "--force")
    assert_one_line_error(proc, "holds the input")
    assert (sweep / "sweep.csv").exists()
    proc = cli_here("figures", sweep, "--out", tmp_path, "--force")
    assert_one_line_error(proc, "holds the input")
    proc = cli_here("figures", sweep, sweep, "--out", tmp_path / "f")
    assert_one_line_error(proc, "named twice")
    (tmp_path / "junk").mkdir()
    (tmp_path / "junk" / "sweep.csv").write_text("a,b\n1,2\n")
    assert_one_line_error(cli_here("figures", tmp_path / "junk", "--out", tmp_path / "f"),
                          "no name column")
    (tmp_path / "junk" / "sweep.csv").write_bytes(bytes(range(256)) * 4)
    assert_one_line_error(cli_here("figures", tmp_path / "junk", "--out", tmp_path / "f"),
                          "not a sweep table")
    (tmp_path / "rep").mkdir()
    (tmp_path / "rep" / "summary.json").write_text("[]")
    assert_one_line_error(cli_here("figures", tmp_path / "rep", "--out", tmp_path / "f"),
                          "not a reprocess summary")
    rows = (sweep / "sweep.csv").read_text().splitlines()
    header = rows[0].split(",")
    cells = rows[1].split(",")
    cells[header.index("s_L")] = "abc"
    (sweep / "sweep.csv").write_text("\n".join([rows[0], ",".join(cells), *rows[2:]]) + "\n")
    assert_one_line_error(cli_here("figures", sweep, "--out", tmp_path / "f"), "not a number")
    assert not (tmp_path / "f").exists()
