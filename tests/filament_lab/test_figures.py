"""`filament-lab figures`: fits checked on an exact hand case, the sweeping model against the
paper's W² argument, the committed figures reproduced from the committed sweeps, bad input."""

import json
from pathlib import Path

import cv2
import numpy as np
import pytest
from filament_lab.figures import figures
from support import assert_one_line_error

ROOT = Path(__file__).parents[2]
PNGS = ("fig3_s_norm_vs_lp.png", "tau_over_t_star.png", "fig4_master_curve.png",
        "collapse_n_tracers.png", "mean_radius.png", "psd_windows.png")


def _report(folder, *, W_over_D, s_L, lp_over_lc, n_beads, counts, saturated=True):
    folder.mkdir(parents=True)
    D = 0.05
    summary = {"system": "sim", "n_frames": 100, "duration_s": 1000.0, "n_tracers": 600,
               "n_beads": n_beads, "arena_diameter_m": D, "lc_m": (n_beads - 1) * 1e-3,
               "s_L": s_L if saturated else None, "s_L_err": 0.01 * s_L,
               "s_norm_L": s_L / 600 if saturated else None, "saturated": saturated,
               "growth": {"saturated": saturated, "s_L": s_L},
               "t_star": 100.0, "tau_over_t_star": 30.0 if saturated else None,
               "lp_over_lc": lp_over_lc, "W_m": W_over_D * D, "W_over_D": W_over_D,
               "psd": {w: {"t_from_s": a, "t_to_s": b, "counts": counts, "fit": None}
                       for w, a, b in (("start", 0, 50), ("15 t*", 1450, 1550),
                                       ("late", 800, 1000))}}
    (folder / "summary.json").write_text(json.dumps(summary))


def test_exact_master_curve_and_table_s2(tmp_path):
    # ⟨s⟩_L = 300 (W/D)^1.5 exactly (s_L = ⟨s⟩_L − 1 > 0 at every W), and P(s) ∝ s^-2
    # e^(-s/10) exactly (counts × 10⁹, rounded).
    sizes = np.arange(60)
    pdf = np.where(sizes > 0, np.maximum(sizes, 1.0) ** -2.0 * np.exp(-sizes / 10), 0)
    counts = [int(c) for c in np.round(1e9 * pdf)]
    for k, x in enumerate((0.05, 0.08, 0.12, 0.2, 0.3)):
        _report(tmp_path / "in" / f"r{k}", W_over_D=x, s_L=300 * x**1.5 - 1,
                lp_over_lc=0.1 * (k + 1), n_beads=(9, 37)[k % 2], counts=counts)
    _report(tmp_path / "in" / "open", W_over_D=0.1, s_L=50.0, lp_over_lc=0.3, n_beads=18,
            counts=counts, saturated=False)  # not saturated: drawn open, never fitted
    result = figures(sorted((tmp_path / "in").iterdir()), tmp_path / "out")
    master = result["master_curve"]
    assert master["W_exponent"] == pytest.approx(1.5, abs=1e-9) and master["n_runs"] == 5
    assert master["prefactor"] == pytest.approx(300.0, rel=1e-9)
    assert master["W_exponent_ci95"] == pytest.approx([1.5, 1.5], abs=1e-6)
    for window in ("start", "15 t*", "late"):
        cell = result["table_s2"]["sim"][window]
        assert cell["exponent"] == pytest.approx(-2.0, abs=1e-6) and cell["n_runs"] == 6
        assert cell["inv_s_star"] == pytest.approx(0.1, abs=1e-7)
    assert result["tau_over_t_star"]["sim"] == {"mean": 30.0, "sd": 0.0, "n": 5}
    assert result["psd_windows"]["run"] in {f"r{k}" for k in range(5)} | {"open"}
    md = (tmp_path / "out" / "table_s2.md").read_text()
    assert "| ≈ 15 t* | -2.00 ± 0.00 |" in md
    csv_text = (tmp_path / "out" / "table_s2.csv").read_text().splitlines()
    assert csv_text[0] == "window,sim_exponent,sim_exponent_err"
    assert csv_text[1].startswith("0 t*,-2,")
    for name in PNGS:
        image = cv2.imread(str(tmp_path / "out" / name))
        assert image is not None and image.std() > 5, name  # decodes, and is not blank


def test_the_sweeping_model_against_the_w_squared_argument(tmp_path):
    """The committed sweeping-model sweep (L = 100, N_t = 800, W = 3…17): ⟨s⟩_L grows as a
    power of W near the paper's W²; measured 1.69 ± 0.05 (finite W/L pulls it below 2)."""
    result = figures([ROOT / "sweeps" / "sweeping"], tmp_path / "out")
    model = result["sweeping_model"]
    assert model["n_runs"] >= 10 and 1.4 < model["W_exponent"] < 2.2
    assert result["master_curve"] is None  # no filament data among the inputs


def test_the_committed_figures_are_reproduced(tmp_path, monkeypatch):
    """sweeps/figures was made by `filament-lab figures` from the committed sweeps (its
    figures.json names them); made again now, every number is the same."""
    committed = ROOT / "sweeps" / "figures"
    inputs = json.loads((committed / "figures.json").read_text())["inputs"]
    assert "sweeps/sweeping" in inputs
    monkeypatch.chdir(ROOT)
    result = figures([Path(p) for p in inputs], tmp_path / "out")
    expected = json.loads((committed / "figures.json").read_text())
    # Fits (LAPACK) on another CPU round differently (~1e-14), and the forecast's scores come
    # from curve_fit's iterations, which stop at a relative change of 1.5e-8: another CPU's
    # rounding moves those by ~1e-9. Everything else, names, counts and nulls, is equal.
    forecast, expected_forecast = result.pop("forecast_error"), expected.pop("forecast_error")
    assert len(forecast) == len(expected_forecast) >= 8
    _assert_close(forecast, expected_forecast, rel=1e-6, at="forecast_error")
    _assert_close(result, expected, rel=1e-9, at="figures.json")
    for name in (*PNGS, "table_s2.csv", "table_s2.md", "forecast_error.csv"):
        assert (committed / name).is_file(), name
    for name in ("table_s2.md", "forecast_error.md"):
        assert (tmp_path / "out" / name).read_text() == (committed / name).read_text(), name
    curve, expected_curve = (json.loads((folder / "master_curve.json").read_text())
                             for folder in (tmp_path / "out", committed))
    assert curve.pop("exponent_ci95") == pytest.approx(expected_curve.pop("exponent_ci95"))
    assert curve == pytest.approx(expected_curve)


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
    import shutil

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


def test_the_readme_quotes_the_committed_figures():
    """The README's Table S2 row and master-curve exponent are the committed figures'
    (a row once quoted three runs after the sweep had grown to twelve)."""
    readme = (ROOT / "README.md").read_text()
    committed = json.loads((ROOT / "sweeps" / "figures" / "figures.json").read_text())
    row = next(line for line in readme.splitlines() if line.startswith("| P(s) exponents"))
    cells = [committed["table_s2"]["sim"][w] for w in ("start", "15 t*", "late")]
    quoted = ", ".join(f"{c['exponent']:.2f} ± {c['exponent_err']:.2f}".replace("-", "−")
                       for c in cells)
    assert quoted in row, (quoted, row)
    assert f"the {cells[0]['n_runs']} Fig. 3 runs pooled" in row
    curve = committed["master_curve"]
    low, high = curve["W_exponent_ci95"]
    assert (f"(W/D)^{curve['W_exponent']:.2f} (95 %: {low:.2f}…{high:.2f}" in readme)
    assert f"r² = {curve['r2']:.2f}, `master_curve.r2`" in readme
    model = committed["sweeping_model"]
    low, high = model["exponent_ci95"] if "exponent_ci95" in model else model["W_exponent_ci95"]
    exponent = model.get("exponent", model.get("W_exponent"))
    err = model.get("exponent_err", model.get("W_exponent_err"))
    assert (f"⟨s⟩_L ∝ (W/L)^{exponent:.2f} ± {err:.2f} (95 %: {low:.2f}…{high:.2f})"
            in readme)
