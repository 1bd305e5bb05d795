"""The forecast of s_L (filament_lab_analysis.forecast): the master curve against scipy and
exact cases, its prediction interval against the process that generated the data, and the
combination rules."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import numpy as np
import pytest
from filament_lab_analysis.forecast import MasterCurve, SizeForecast
from filament_lab_analysis.growth import fit_growth
from scipy import stats

ROOT = Path(__file__).resolve().parents[2]


def _curve(exponent=1.5, prefactor=0.3, n_tracers=600):
    """⟨s̃⟩_L = prefactor (W/D)^exponent exactly at five W/D."""
    x = np.array([0.05, 0.08, 0.1, 0.15, 0.2])
    return MasterCurve.fit(x, prefactor * x**exponent, n_tracers=n_tracers)


def test_exact_power_law_comes_back_exactly():
    curve = _curve()
    assert curve.exponent == pytest.approx(1.5, abs=1e-12)
    assert curve.prefactor == pytest.approx(0.3, rel=1e-12)
    assert curve.residual_sd == pytest.approx(0, abs=1e-12)
    forecast = SizeForecast(curve).compute(W_over_D=0.12, n_tracers=600)
    expected = 600 * 0.3 * 0.12**1.5  # s_L = N_t ⟨s̃⟩_L
    assert forecast.s_L == pytest.approx(expected, rel=1e-9)
    low, high = forecast.interval
    assert low == pytest.approx(expected, rel=1e-6) and high == pytest.approx(expected, rel=1e-6)
    assert forecast.source == "master curve" and forecast.series_weight == 0.0
    assert forecast.warnings == []
    assert eval(repr(curve), {"MasterCurve": MasterCurve}) == curve


def test_fit_agrees_with_scipy_linregress():
    rng = np.random.default_rng(3)
    x = np.geomspace(0.03, 0.3, 9)
    y = 40 * x**0.6 * np.exp(rng.normal(0, 0.1, len(x)))
    curve = MasterCurve.fit(x, y, n_tracers=600)
    ref = stats.linregress(np.log(x), np.log(y))
    assert curve.exponent == pytest.approx(ref.slope, rel=1e-12)
    assert curve.exponent_err == pytest.approx(ref.stderr, rel=1e-9)
    assert math.log(curve.prefactor) == pytest.approx(ref.intercept, rel=1e-12)
    half = stats.t.ppf(0.975, len(x) - 2) * ref.stderr
    assert curve.exponent_ci95 == pytest.approx((ref.slope - half, ref.slope + half))
    # Fewer than three runs, or one W/D, fit nothing.
    assert MasterCurve.fit(x[:2], y[:2], n_tracers=600) is None
    assert MasterCurve.fit(np.full(4, 0.1), y[:4], n_tracers=600) is None


def test_prediction_interval_covers_95_percent_of_new_runs():
    """Truth from the generating process: lines with Gaussian scatter in ln⟨s⟩_L, six runs each
    (the committed sweep's size); a new run at a W/D near the end of the range is inside the 95 %
    interval 95 % of the time (2 000 trials: ± 1.5 % at 3σ)."""
    rng = np.random.default_rng(11)
    x = np.geomspace(0.05, 0.16, 6)
    inside = 0
    trials = 2000
    for _ in range(trials):
        y = 44 * x**0.6 * np.exp(rng.normal(0, 0.05, len(x)))
        curve = MasterCurve.fit(x, y, n_tracers=600)
        new = 600 * 44 * 0.15**0.6 * math.exp(rng.normal(0, 0.05))
        low, high = SizeForecast(curve).compute(W_over_D=0.15, n_tracers=600).interval
        inside += low <= new <= high
    assert inside / trials == pytest.approx(0.95, abs=0.015)


def _series(s_l=10.0, k=1 / 500, t_end=3000.0, noise=0.02, seed=0):
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, t_end, 1.0)
    return t, 1 + s_l * -np.expm1(-k * t) + rng.normal(0, noise, len(t))


def test_a_saturated_series_refines_the_curve_by_inverse_variance():
    curve = MasterCurve.fit(np.array([0.05, 0.1, 0.15, 0.2]),
                            np.array([7.0, 9.5, 13.0, 14.0]) / 600, n_tracers=600)
    t, s = _series()
    fit = fit_growth(t, s)
    assert fit.saturated
    both = SizeForecast(curve).compute(W_over_D=0.1, n_tracers=600, t_s=t, mean_size=s)
    alone = SizeForecast(None).compute(W_over_D=0.1, n_tracers=600, t_s=t, mean_size=s)
    assert alone.s_L == pytest.approx(fit.s_L, rel=1e-12) and alone.series_weight == 1.0
    # By hand: ln s_L of each (the curve's ln⟨s̃⟩_L + ln N_t), weights 1/σ², the series' σ
    # inflated by the AR(1) factor.
    mu_c, sd_c = curve.log_size(0.1)
    mu_c += math.log(600)
    rho = both.residual_rho
    sd_s = fit.s_L_err * math.sqrt((1 + rho) / (1 - rho)) / fit.s_L
    w_c, w_s = sd_c**-2, sd_s**-2
    mean = (w_c * mu_c + w_s * math.log(fit.s_L)) / (w_c + w_s)
    assert both.s_L == pytest.approx(math.exp(mean), rel=1e-12)
    assert both.series_weight == pytest.approx(w_s / (w_c + w_s), rel=1e-12)
    assert both.source == "master curve and ⟨s⟩(t)" and both.series_weight > 0.9
    low, high = both.interval
    assert high - low == pytest.approx(
        math.exp(mean + 1.96 / math.sqrt(w_c + w_s))
        - math.exp(mean - 1.96 / math.sqrt(w_c + w_s)), rel=1e-3)


def test_an_unsaturated_series_is_no_evidence_but_a_floor():
    curve = _curve(exponent=0.6, prefactor=44.0 / 600)
    prior = SizeForecast(curve).compute(W_over_D=0.1, n_tracers=600).s_L
    t, s = _series(s_l=10.0, t_end=300.0)  # 0.6 relaxation times: the fit is not the plateau
    assert not fit_growth(t, s).saturated
    early = SizeForecast(curve).compute(W_over_D=0.1, n_tracers=600, t_s=t, mean_size=s)
    assert early.s_L == pytest.approx(prior, rel=1e-12) and not early.floored
    assert early.floor_s_L == pytest.approx(np.mean(s[t >= 0.9 * t[-1]]) - 1, rel=1e-12)
    # Already above the curve's value: raised to the level reached, with its interval.
    t, s = _series(s_l=40.0, t_end=600.0, k=1 / 800)
    high = SizeForecast(curve).compute(W_over_D=0.1, n_tracers=600, t_s=t, mean_size=s)
    level = np.mean(s[t >= 0.9 * t[-1]]) - 1
    assert level > prior and high.floored
    assert high.s_L == pytest.approx(level, rel=1e-12) and high.interval[0] == pytest.approx(
        level, rel=1e-12)


def test_other_n_tracers_scale_by_the_collapse_and_say_so():
    curve = _curve(exponent=0.6, prefactor=44.0 / 600)
    full = SizeForecast(curve).compute(W_over_D=0.1, n_tracers=600).s_L
    half = SizeForecast(curve).compute(W_over_D=0.1, n_tracers=300)
    assert half.s_L == pytest.approx(full / 2, rel=1e-12)
    outside = SizeForecast(curve).compute(W_over_D=0.5, n_tracers=300)
    assert any("N_t = 300" in w for w in half.warnings)
    assert any("outside the master curve" in w for w in outside.warnings)
    nothing = SizeForecast(curve).compute(W_over_D=None, n_tracers=600)
    assert nothing.s_L is None and nothing.interval is None and nothing.source is None
    assert nothing.to_dict()["s_L"] is None


def test_packaged_curve_is_the_committed_sweeps():
    packaged = MasterCurve.load()
    committed = json.loads((ROOT / "sweeps" / "figures" / "master_curve.json").read_text())
    assert packaged == MasterCurve.from_dict(committed)
    figures = json.loads((ROOT / "sweeps" / "figures" / "figures.json").read_text())
    # scipy's linregress (figures' Fig. 4) and this fit agree on the committed runs.
    assert packaged.exponent == pytest.approx(figures["master_curve"]["W_exponent"], rel=1e-9)
    assert packaged.n_runs == figures["master_curve"]["n_runs"]


@pytest.mark.parametrize("content, message", [
    (None, "cannot be read"),
    (b"\x89PNG\r\n\x1a\n\x00\x00", "not JSON"),
    (b"[1, 2]", "a JSON object"),
    (b'{"quantity": "s_norm_L", "exponent": 1}', "exponent_err is missing"),
    (b'{"quantity": "s_norm_L", "exponent": "1"}', "not a number"),
    (json.dumps({k: v for k, v in _curve().to_dict().items() if k != "quantity"}).encode(),
     "not a master curve of ⟨s̃⟩_L = s_L / N_t"),
    (json.dumps({**_curve().to_dict(), "residual_sd": float("nan")}).encode(), "not a number"),
    (json.dumps({**_curve().to_dict(), "n_runs": 2}).encode(), "n_runs = 2 lies outside"),
    (json.dumps({**_curve().to_dict(), "n_runs": 8.5}).encode(), "not a whole number"),
    (json.dumps({**_curve().to_dict(), "n_runs": 10**30}).encode(), "n_runs = "),
    (json.dumps({**_curve().to_dict(), "exponent_err": -0.1}).encode(), "exponent_err = -0.1"),
    (json.dumps({**_curve().to_dict(), "residual_sd": 1e200}).encode(), "residual_sd = 1e\\+200"),
    (json.dumps({**_curve().to_dict(), "log_size_at_centre": 710}).encode(),
     "log_size_at_centre = 710"),
    (json.dumps({**_curve().to_dict(), "exponent": -2000}).encode(), "exponent = -2000"),
    (json.dumps({k: v for k, v in _curve().to_dict().items() if k != "n_tracers"}).encode(),
     "n_tracers is missing"),
    (json.dumps({**_curve().to_dict(), "prefactor": 10 * _curve().prefactor}).encode(),
     "prefactor .* disagrees"),
])
def test_bad_curve_files_are_one_line(tmp_path, content, message):
    path = tmp_path / "curve.json"
    if content is not None:
        path.write_bytes(content)
    with pytest.raises(ValueError, match=message) as err:
        MasterCurve.load(path)
    assert "\n" not in str(err.value) and "curve.json" in str(err.value)


def test_correlated_noise_widens_the_series_interval_to_its_coverage():
    """A plateau with AR(1) noise (ρ = 0.9, as in a cluster-size series): the fit's own error
    assumes independent points and would cover the true s_L far less than 95 % of the time;
    inflated by √((1 + ρ)/(1 − ρ)) it covers it near 95 % (200 series)."""
    rng = np.random.default_rng(5)
    t = np.arange(0.0, 3000.0, 1.0)
    inside, rhos = 0, []
    for _ in range(200):
        noise = np.empty(len(t))
        noise[0] = rng.normal(0, 0.1)
        for i in range(1, len(t)):
            noise[i] = 0.9 * noise[i - 1] + rng.normal(0, 0.1 * math.sqrt(1 - 0.81))
        s = 1 + 10.0 * -np.expm1(-t / 500) + noise
        forecast = SizeForecast(None).compute(W_over_D=None, n_tracers=600, t_s=t, mean_size=s)
        if forecast.s_L is None:
            continue
        rhos.append(forecast.residual_rho)
        low, high = forecast.interval
        inside += low <= 10.0 <= high
    assert len(rhos) >= 190 and np.median(rhos) == pytest.approx(0.9, abs=0.03)
    assert 0.88 <= inside / len(rhos) <= 0.99


def test_a_curve_file_may_start_with_a_byte_order_mark_and_a_pipe_is_refused(tmp_path):
    path = tmp_path / "curve.json"
    path.write_bytes(b"\xef\xbb\xbf" + json.dumps(_curve().to_dict()).encode())
    assert MasterCurve.load(path) == _curve()
    pipe = tmp_path / "pipe.json"
    os.mkfifo(pipe)
    with pytest.raises(ValueError, match="not a file"):
        MasterCurve.load(pipe)  # never opened: reading a pipe would wait for a writer


def test_a_run_above_the_curves_whole_interval_has_no_high_end():
    curve = _curve(exponent=0.6, prefactor=44.0 / 600)
    t, s = _series(s_l=60.0, t_end=600.0, k=1 / 800)
    forecast = SizeForecast(curve).compute(W_over_D=0.1, n_tracers=600, t_s=t, mean_size=s)
    level = np.mean(s[t >= 0.9 * t[-1]]) - 1
    assert forecast.interval == (pytest.approx(level, rel=1e-12), None)
    assert forecast.source == "level reached" and forecast.to_dict()["high"] is None
    assert any("does not describe this run" in w for w in forecast.warnings)


def test_outside_the_curves_range_the_curve_is_not_read():
    """W/D beyond the fitted runs' range, near (0.25) or absurd (1e200): no extrapolation, no
    forecast from the curve, and a warning; with a saturated series, the series alone."""
    curve = _curve(exponent=0.6, prefactor=44.0 / 600)
    for w in (0.25, 1e200):
        forecast = SizeForecast(curve).compute(W_over_D=w, n_tracers=600)
        assert forecast.s_L is None and forecast.interval is None and forecast.curve_s_L is None
        assert any("not read there" in text for text in forecast.warnings)
    t, s = _series()
    series = SizeForecast(curve).compute(W_over_D=0.25, n_tracers=600, t_s=t, mean_size=s)
    assert series.source == "⟨s⟩(t)" and series.series_weight == 1.0


def test_a_start_up_transient_does_not_outweigh_the_curve():
    """The same fast start as tests/analysis/test_growth.py, scored with the run's t*: the
    series does not enter, and the forecast is the curve's."""
    from filament_lab_analysis.growth import saturating

    curve = MasterCurve.fit(np.array([0.05, 0.1, 0.15, 0.2]),
                            np.array([0.7, 1.0, 1.3, 1.5]) / 100, n_tracers=100)
    t = np.arange(0, 219.0, 1.0)
    s = saturating(t, 0.01, 1 / 8.0) + np.random.default_rng(3).normal(0, 2e-4, len(t))
    fooled = SizeForecast(curve).compute(W_over_D=0.1, n_tracers=100, t_s=t, mean_size=s)
    assert fooled.series_weight > 0.5 and fooled.s_L < 0.1
    judged = SizeForecast(curve).compute(W_over_D=0.1, n_tracers=100, t_s=t, mean_size=s,
                                         t_star_s=73.0)
    assert judged.series_weight == 0.0 and judged.source == "master curve"
    assert judged.s_L == pytest.approx(judged.curve_s_L, rel=1e-12)
    assert judged.s_L == pytest.approx(math.exp(curve.log_size(0.1)[0]) * 100, rel=1e-12)


def _fields():
    """A curve's fields as from_dict takes them, without the prefactor (so a field moved to a
    bound is not refused for disagreeing with it)."""
    return {k: v for k, v in _curve().to_dict().items() if k != "prefactor"}


def test_the_curve_file_holds_every_field_by_name():
    values = _curve().to_dict()
    assert set(values) == {"exponent", "exponent_err", "log_centre", "log_size_at_centre",
                           "log_size_at_centre_err", "residual_sd", "n_runs", "n_tracers",
                           "W_over_D_min", "W_over_D_max", "quantity", "prefactor",
                           "exponent_ci95", "reading"}
    assert values["quantity"] == "s_norm_L" and values["prefactor"] == pytest.approx(0.3)
    assert values["reading"] == ("ln(s_L / N_t) = log_size_at_centre + exponent·(ln(W/D) − "
                                 "log_centre)")
    assert values["exponent_ci95"] == list(_curve().exponent_ci95)


@pytest.mark.parametrize("name, low, high", [
    ("exponent", -20.0, 20.0), ("exponent_err", 0.0, 10.0), ("log_centre", -15.0, 15.0),
    ("log_size_at_centre", -50.0, 50.0), ("log_size_at_centre_err", 0.0, 10.0),
    ("residual_sd", 0.0, 10.0), ("n_runs", 3, 10**6), ("n_tracers", 1, 10**9),
    ("W_over_D_min", 1e-6, 1e6), ("W_over_D_max", 1e-6, 1e6)])
def test_each_field_is_taken_at_its_bounds_and_refused_past_them(name, low, high):
    """Each field's range is closed: its bounds are read, a value past either is one line
    naming the field, the value and the range."""
    whole = name in ("n_runs", "n_tracers")
    step = 1 if whole else (abs(low) or 1e-7) * 0.5 if low else 0.5
    for value, ok in ((low, True), (high, True), (low - step, False),
                      (high + (1 if whole else 0.5 * high or 0.5), False)):
        values = {**_fields(), name: value}
        if ok and name == "W_over_D_min":  # its partner follows, inside its own range
            values["W_over_D_max"] = max(values["W_over_D_max"], value)
        if ok and name == "W_over_D_max":
            values["W_over_D_min"] = min(values["W_over_D_min"], value)
        if ok:
            curve = MasterCurve.from_dict(values)
            assert getattr(curve, name) == value
            assert type(getattr(curve, name)) is (int if whole else float)
        else:
            with pytest.raises(ValueError) as err:
                MasterCurve.from_dict(values)
            assert str(err.value) == (f"not a master curve: {name} = {value!r} lies outside "
                                      f"{low:g}…{high:g}")


def test_refusals_of_a_curve_file_word_for_word(tmp_path):
    """What a user reads for each damaged file, whole."""
    path = tmp_path / "curve.json"

    def refusal(content=None, values=None):
        if values is not None:
            content = json.dumps(values).encode()
        if content is not None:
            path.write_bytes(content)
        with pytest.raises(ValueError) as err:
            MasterCurve.load(path)
        return str(err.value)

    assert refusal() == f"{path}: cannot be read (No such file or directory)"
    assert refusal(b"\x89PNG\r\n\x1a\n\xff\x00") == f"{path}: not JSON (a binary file?)"
    assert refusal(b"{") == f"{path}: not JSON"
    assert refusal(b"[1, 2]") == f"{path}: not a master curve (a JSON object)"
    assert refusal(values={**_fields(), "quantity": "ln(s_L+1)"}) == (
        f"{path}: not a master curve of ⟨s̃⟩_L = s_L / N_t (\"quantity\": \"s_norm_L\" is "
        "missing; a curve of ln(s_L + 1) from an older release? refit it with filament-lab "
        "figures)")
    fields = _fields()
    del fields["residual_sd"]
    assert refusal(values=fields) == f"{path}: not a master curve: residual_sd is missing"
    assert refusal(values={**_fields(), "exponent": "1.5"}) == (
        f"{path}: not a master curve: exponent is '1.5', not a number")
    assert refusal(values={**_fields(), "n_tracers": 600.5}) == (
        f"{path}: not a master curve: n_tracers is 600.5, not a whole number")
    assert refusal(values={**_fields(), "n_runs": 5.5}) == (
        f"{path}: not a master curve: n_runs is 5.5, not a whole number")
    assert refusal(values={**_fields(), "W_over_D_min": 0.3, "W_over_D_max": 0.2}) == (
        f"{path}: not a master curve: W_over_D_min is above W_over_D_max")
    curve = _curve()
    assert refusal(values={**curve.to_dict(), "prefactor": 0.31}) == (
        f"{path}: not a master curve: prefactor 0.31 disagrees with exp(log_size_at_centre − "
        f"exponent·log_centre) = {curve.prefactor:.6g}; the forecast reads the latter (edit "
        "those)")
    assert MasterCurve.from_dict({**curve.to_dict(), "prefactor": curve.prefactor * (1 + 9e-7)})
    (tmp_path / "dir").mkdir()
    with pytest.raises(ValueError) as err:
        MasterCurve.load(tmp_path / "dir")
    assert str(err.value) == f"{tmp_path / 'dir'}: not a file"
    whole = MasterCurve.from_dict({**_fields(), "n_runs": 5.0, "W_over_D_min": 0.2,
                                   "W_over_D_max": 0.2})
    assert whole.n_runs == 5 and type(whole.n_runs) is int and type(whole.n_tracers) is int
