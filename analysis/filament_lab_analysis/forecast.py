"""A forecast of the end state s_L while a run is still going: the master curve, then the data.

Two sources of information about s_L = ⟨s⟩_L − 1 exist early in a run:

- the **master curve** ⟨s̃⟩_L = s_L / N_t = a (W/D)^b, the paper's Fig. 4 in its own quantity
  (the normalised size of .tex line 153, plotted against W/D in Fig. 4, lines 167–172), fitted
  on finished runs of the committed sweep, read at the sweep width W measured so far. Its
  interval is the regression's prediction interval for a new run: the uncertainty of the line
  plus the runs' scatter about it;
- the **⟨s⟩(t) series so far**, through the saturating-exponential fit of
  :func:`filament_lab_analysis.growth.fit_growth`, once that fit passes the saturation criterion of
  docs/analysis.md. Before, the fit is no evidence: early series are S-shaped or still
  pairing, and their fits give confident plateaus far below the end state (measured: a tenth of
  it at t = t*, with errors of a few per cent). Its standard error assumes independent points;
  the residuals of a cluster-size series are strongly correlated from frame to frame, so the
  error is inflated by the AR(1) factor √((1 + ρ)/(1 − ρ)) of the residuals' lag-one
  autocorrelation ρ;
- and a floor: until then, ⟨s⟩ grows on average, so the end state is at least the level
  already reached, the mean of ⟨s⟩ − 1 over the last tenth of the elapsed time. A forecast
  (or the low end of its interval) below it is raised to it.

Curve and fit are combined as independent Gaussian estimates of ln s_L (inverse-variance
weights): early, the curve alone; once the series has saturated, mostly the series. N_t enters
through the paper's collapse: s_L = N_t ⟨s̃⟩_L (⟨s̃⟩_L does not depend on N_t, SI Fig. S5).
The curve knows nothing of systems other than the ones it was fitted on (the packaged one: the
simulator at D = 50 σ, N_t = 600). Outside the W/D range of its runs it is not read at all
(no extrapolation, no widened guess): the forecast then comes from the series alone, or is
withheld, and a warning says so.

The forecast's measured error against the final s_L, as a function of the elapsed t/t*, is in
the README (``sweeps/forecast_error.py``).
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
from filament_lab_bags.values import is_real
from scipy import special

from .growth import GrowthFit, fit_growth, observed_level

#: The master curve of the committed sweep (``filament-lab figures``' ``master_curve.json``).
PACKAGED = "master_curve.json"
#: The quantity a master-curve file fits (its ``quantity`` key): ⟨s̃⟩_L = s_L / N_t.
QUANTITY = "s_norm_L"
#: Two-sided level of every interval here.
LEVEL = 0.95
_Z = 1.959963984540054
#: The largest lag-one autocorrelation used for the inflation (a factor of 14 on the error).
MAX_RHO = 0.99
#: Each field's accepted range: wide enough for any real sweep, narrow enough that no
#: forecast overflows a float (ln⟨s⟩_L stays within ±10³ for W/D in 10⁻⁶…10⁶).
_RANGES = {"exponent": (-20.0, 20.0), "exponent_err": (0.0, 10.0),
           "log_centre": (-15.0, 15.0), "log_size_at_centre": (-50.0, 50.0),
           "log_size_at_centre_err": (0.0, 10.0), "residual_sd": (0.0, 10.0),
           "n_runs": (3, 10**6), "n_tracers": (1, 10**9),
           "W_over_D_min": (1e-6, 1e6), "W_over_D_max": (1e-6, 1e6)}


@dataclass(frozen=True)
class MasterCurve:
    """ln⟨s̃⟩_L = c + b (ln(W/D) − x̄), ⟨s̃⟩_L = s_L / N_t, fitted by least squares on runs.

    Centred so that c and b are uncorrelated. ⟨s̃⟩_L = prefactor · (W/D)^exponent. The file
    names its quantity (``"quantity": "s_norm_L"``): a curve of another quantity (the ln(s_L + 1)
    of releases before this one) is refused rather than read with the wrong meaning.

    Attributes:
        exponent: b, dimensionless.
        exponent_err: Its standard error.
        log_centre: x̄, the mean of ln(W/D) over the runs.
        log_size_at_centre: c, the fitted ln⟨s̃⟩_L at x̄.
        log_size_at_centre_err: Its standard error.
        residual_sd: Standard deviation of the runs' ln⟨s̃⟩_L about the line (n − 2 degrees of
            freedom).
        n_runs: Runs fitted.
        n_tracers: N_t of those runs (their median if they differ).
        W_over_D_min: Smallest W/D fitted.
        W_over_D_max: Largest W/D fitted.
    """

    exponent: float
    exponent_err: float
    log_centre: float
    log_size_at_centre: float
    log_size_at_centre_err: float
    residual_sd: float
    n_runs: int
    n_tracers: int
    W_over_D_min: float
    W_over_D_max: float

    @classmethod
    def fit(cls, W_over_D: np.ndarray, s_norm_L: np.ndarray, *,
            n_tracers: np.ndarray | int) -> MasterCurve | None:
        """Fit the curve to finished runs.

        Args:
            W_over_D: W/D of each run, shape (n,).
            s_norm_L: Its ⟨s̃⟩_L = s_L / N_t, shape (n,).
            n_tracers: N_t of each run, shape (n,), or one for all.

        Returns:
            The curve, or None with fewer than three usable runs (positive and finite) or a
            single W/D.
        """
        x = np.asarray(W_over_D, dtype=np.float64)
        y = np.asarray(s_norm_L, dtype=np.float64)
        counts = np.broadcast_to(np.asarray(n_tracers, dtype=np.float64), x.shape)
        keep = (x > 0) & (y > 0) & np.isfinite(x) & np.isfinite(y)
        x, y, counts = x[keep], y[keep], counts[keep]
        if len(x) < 3 or np.ptp(np.log(x)) == 0:
            return None
        lx, ly = np.log(x), np.log(y)
        centre = float(lx.mean())
        dx = lx - centre
        sxx = float(np.dot(dx, dx))
        slope = float(np.dot(dx, ly - ly.mean())) / sxx
        resid = ly - ly.mean() - slope * dx
        sd = math.sqrt(float(np.dot(resid, resid)) / (len(x) - 2)) if len(x) > 2 else 0.0
        return cls(exponent=slope, exponent_err=sd / math.sqrt(sxx), log_centre=centre,
                   log_size_at_centre=float(ly.mean()),
                   log_size_at_centre_err=sd / math.sqrt(len(x)), residual_sd=sd,
                   n_runs=int(len(x)), n_tracers=int(round(float(np.median(counts)))),
                   W_over_D_min=float(x.min()), W_over_D_max=float(x.max()))

    def __repr__(self) -> str:
        fields = ", ".join(f"{k}={v!r}" for k, v in asdict(self).items())
        return f"MasterCurve({fields})"

    @property
    def prefactor(self) -> float:
        """a in ⟨s̃⟩_L = a (W/D)^b."""
        return math.exp(self.log_size_at_centre - self.exponent * self.log_centre)

    @property
    def exponent_ci95(self) -> tuple[float, float]:
        """The exponent's 95 % interval (Student's t, n − 2 degrees of freedom)."""
        half = _t975(self.n_runs - 2) * self.exponent_err
        return self.exponent - half, self.exponent + half

    def log_size(self, W_over_D: float) -> tuple[float, float]:
        """ln⟨s̃⟩_L predicted for a new run at this W/D and its standard deviation.

        The deviation is the prediction's (line and scatter), scaled by t/z so that ±1.96 of it
        is the 95 % Student interval with n − 2 degrees of freedom.
        """
        dx = math.log(W_over_D) - self.log_centre
        var = (self.log_size_at_centre_err**2 + (self.exponent_err * dx) ** 2
               + self.residual_sd**2)
        return (self.log_size_at_centre + self.exponent * dx,
                math.sqrt(var) * _t975(self.n_runs - 2) / _Z)

    def to_dict(self) -> dict[str, Any]:
        """Every field, plus the prefactor and the exponent's interval (JSON-ready)."""
        return {**asdict(self), "quantity": QUANTITY, "prefactor": self.prefactor,
                "exponent_ci95": list(self.exponent_ci95),
                "reading": "ln(s_L / N_t) = log_size_at_centre + exponent·(ln(W/D) − "
                           "log_centre)"}

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> MasterCurve:
        """The curve from :meth:`to_dict`'s output (extra keys ignored; a ``prefactor``, if
        given, must agree with the centred form it is derived from).

        Raises:
            ValueError: A value is missing, not a number, or out of its range (one line that
                names the field).
        """
        parsed: dict[str, Any] = {}
        if values.get("quantity") != QUANTITY:
            raise ValueError(f"not a master curve of ⟨s̃⟩_L = s_L / N_t (\"quantity\": "
                             f"\"{QUANTITY}\" is missing; a curve of ln(s_L + 1) from an older "
                             "release? refit it with filament-lab figures)")
        for name, (low, high) in _RANGES.items():
            value = values.get(name)
            if value is None:
                raise ValueError(f"not a master curve: {name} is missing")
            if not is_real(value):
                raise ValueError(f"not a master curve: {name} is {value!r}, not a number")
            if name in ("n_runs", "n_tracers") and value != int(value):
                raise ValueError(f"not a master curve: {name} is {value!r}, not a whole number")
            if not low <= value <= high:
                raise ValueError(f"not a master curve: {name} = {value!r} lies outside "
                                 f"{low:g}…{high:g}")
            parsed[name] = int(value) if name in ("n_runs", "n_tracers") else float(value)
        if not parsed["W_over_D_min"] <= parsed["W_over_D_max"]:
            raise ValueError("not a master curve: W_over_D_min is above W_over_D_max")
        curve = cls(**parsed)
        given = values.get("prefactor")
        if isinstance(given, (int, float)) and not isinstance(given, bool) and \
                not math.isclose(given, curve.prefactor, rel_tol=1e-6):  # NaN disagrees too
            raise ValueError(f"not a master curve: prefactor {given!r} disagrees with "
                             f"exp(log_size_at_centre − exponent·log_centre) = "
                             f"{curve.prefactor:.6g}; the forecast reads the latter (edit those)")
        return curve

    @classmethod
    def load(cls, path: Path | None = None) -> MasterCurve:
        """Read a ``master_curve.json``; the packaged one (the committed sweep) by default.

        Raises:
            ValueError: The file cannot be read or is not a master curve (one line, for the
                user).
        """
        try:
            if path is None:
                data = resources.files("filament_lab_analysis").joinpath("data", PACKAGED)
                text = data.read_text("utf-8-sig")
            elif not Path(path).is_file():  # a folder, a pipe, a device: never read
                raise ValueError(f"{path}: not a file" if Path(path).exists()
                                 else f"{path}: cannot be read (No such file or directory)")
            else:
                text = Path(path).read_text(encoding="utf-8-sig")
        except OSError as exc:
            raise ValueError(f"{path or PACKAGED}: cannot be read ({exc.strerror or exc})") \
                from None
        except UnicodeDecodeError:
            raise ValueError(f"{path}: not JSON (a binary file?)") from None
        try:
            values = json.loads(text)
        except (json.JSONDecodeError, UnicodeDecodeError):
            raise ValueError(f"{path or PACKAGED}: not JSON") from None
        if not isinstance(values, dict):
            raise ValueError(f"{path or PACKAGED}: not a master curve (a JSON object)")
        try:
            return cls.from_dict(values)
        except ValueError as exc:
            raise ValueError(f"{path or PACKAGED}: {exc}") from None


class SizeForecast:
    """The forecast of s_L = ⟨s⟩_L − 1 from W/D and the ⟨s⟩(t) series so far.

    Args:
        curve: The master curve; None forecasts from the series alone.

    Example:
        >>> SizeForecast(MasterCurve.load()).compute(W_over_D=0.1, n_tracers=600).s_L
    """

    def __init__(self, curve: MasterCurve | None) -> None:
        self.curve = curve
        self._reset()

    def __repr__(self) -> str:
        return f"SizeForecast(curve={self.curve!r})"

    def _reset(self) -> None:
        self._mean = math.nan
        self._sd = math.nan
        self._prior: tuple[float, float] | None = None
        self._series: tuple[float, float] | None = None
        self._fit: GrowthFit | None = None
        self._floor = math.nan
        self._rho = math.nan
        self._warnings: list[str] = []

    def compute(self, *, W_over_D: float | None, n_tracers: int,
                t_s: np.ndarray | None = None, mean_size: np.ndarray | None = None,
                growth: GrowthFit | None | bool = True,
                t_star_s: float | None = None) -> SizeForecast:
        """Forecast from what is known now.

        Args:
            W_over_D: The sweep width measured so far over D; None before W is known.
            n_tracers: N_t of this run.
            t_s: Times of the series so far (s), shape (n,); None for the curve alone.
            mean_size: ⟨s⟩ at those times, shape (n,).
            growth: The series' fit when the caller has it (None: nothing fits); fitted here
                by default.
            t_star_s: The run's t* (s), when known: a series fit relaxing within one passage
                is a start-up transient and does not enter
                (:func:`~filament_lab_analysis.growth.fit_growth`).

        Returns:
            self.
        """
        self._reset()
        if self.curve is not None and W_over_D is not None and W_over_D > 0 and n_tracers > 0:
            if self.curve.W_over_D_min <= W_over_D <= self.curve.W_over_D_max:
                mean, sd = self.curve.log_size(W_over_D)
                # The collapse: s_L = N_t ⟨s̃⟩_L at fixed W/D.
                self._prior = (mean + math.log(n_tracers), sd)
            else:  # never extrapolated: the curve says nothing outside the runs it was fitted on
                self._warnings.append(
                    f"W/D = {W_over_D:.3g} lies outside the master curve's "
                    f"{self.curve.W_over_D_min:.3g}…{self.curve.W_over_D_max:.3g}: the curve is "
                    "not read there")
            if n_tracers != self.curve.n_tracers:
                self._warnings.append(
                    f"N_t = {n_tracers} differs from the master curve's {self.curve.n_tracers}: "
                    "scaled by the N_t collapse")
        if t_s is not None and mean_size is not None and len(t_s) >= 5:
            t = np.asarray(t_s, dtype=np.float64)
            s = np.asarray(mean_size, dtype=np.float64)
            fit = fit_growth(t, s, min_tau_s=t_star_s) if growth is True else growth
            self._fit = fit if isinstance(fit, GrowthFit) else None
            keep = np.isfinite(t) & np.isfinite(s)
            t, s = t[keep], s[keep]
            if fit and fit.saturated and fit.s_L > 0 and math.isfinite(fit.s_L_err):
                self._rho = _lag_one(s - fit(t - t[0]))
                inflation = math.sqrt((1 + self._rho) / (1 - self._rho))
                self._series = (math.log(fit.s_L), fit.s_L_err * inflation / fit.s_L)
            elif len(t):
                level = observed_level(t, s)
                self._floor = math.nan if level is None else level
        estimates = [e for e in (self._prior, self._series) if e is not None and e[1] >= 0]
        exact = [e for e in estimates if e[1] == 0]
        if exact:
            self._mean, self._sd = exact[0][0], 0.0
        elif estimates:
            weights = [1 / e[1] ** 2 for e in estimates]
            self._mean = sum(w * e[0] for w, e in zip(weights, estimates)) / sum(weights)
            self._sd = 1 / math.sqrt(sum(weights))
        if math.isfinite(self._mean) and self._lifted > self._mean + _Z * self._sd:
            self._warnings.append(
                f"⟨s⟩ − 1 = {self._floor:.3g} already lies above the forecast's 95 % interval: "
                "the master curve does not describe this run")
        return self

    @property
    def _lifted(self) -> float:
        """ln(floor), or −inf without a positive floor."""
        return math.log(self._floor) if self._floor > 0 else -math.inf

    @property
    def s_L(self) -> float | None:
        """The forecast of s_L = ⟨s⟩_L − 1 (dimensionless); None when nothing is known."""
        if not math.isfinite(self._mean):
            return None
        return math.exp(max(self._mean, self._lifted))

    @property
    def interval(self) -> tuple[float, float | None] | None:
        """The 95 % interval of s_L, (low, high); None when nothing is known. The low end is
        at least the level reached; when that level is above the whole interval the run has
        outgrown the curve, and the high end is None (unknown)."""
        if not math.isfinite(self._mean):
            return None
        low, high = self._mean - _Z * self._sd, self._mean + _Z * self._sd
        return (math.exp(max(low, self._lifted)),
                math.exp(high) if high > self._lifted else None)

    @property
    def source(self) -> str | None:
        """``master curve``, ``⟨s⟩(t)``, ``master curve and ⟨s⟩(t)``, ``level reached`` (the
        floor: the forecast below what is already collected), or None."""
        if self.floored:
            return "level reached"
        names = [n for n, e in (("master curve", self._prior), ("⟨s⟩(t)", self._series)) if e]
        return " and ".join(names) or None

    @property
    def series_weight(self) -> float | None:
        """The series' share of the combined estimate (0: the curve alone; 1: the series)."""
        if self._series is None:
            return None if self._prior is None else 0.0
        if self._prior is None:
            return 1.0
        wp, ws = (1 / max(e[1], 1e-300) ** 2 for e in (self._prior, self._series))
        return ws / (wp + ws)

    @property
    def curve_s_L(self) -> float | None:
        """The master curve's s_L at this W/D and N_t alone; None without W or a curve."""
        return math.exp(self._prior[0]) if self._prior else None

    @property
    def series_s_L(self) -> float | None:
        """The series fit's s_L alone, saturated or not (only a saturated one enters the
        forecast); None when nothing fits."""
        return self._fit.s_L if self._fit is not None else None

    @property
    def floored(self) -> bool:
        """Whether the forecast was raised to the level already reached."""
        return math.isfinite(self._mean) and self._lifted > self._mean

    @property
    def floor_s_L(self) -> float | None:
        """The level reached, ⟨s⟩ − 1 over the last tenth of the elapsed time, while the series
        has not saturated: the forecast's floor; None otherwise."""
        return self._floor if math.isfinite(self._floor) else None

    @property
    def residual_rho(self) -> float | None:
        """Lag-one autocorrelation of the series fit's residuals, clipped to [0, 0.99]."""
        return self._rho if math.isfinite(self._rho) else None

    @property
    def warnings(self) -> list[str]:
        """Why the forecast may not apply, one line each."""
        return list(self._warnings)

    def to_dict(self) -> dict[str, Any]:
        """summary.json's and /analysis/summary's ``forecast`` block (JSON-ready)."""
        interval = self.interval
        return {"s_L": self.s_L, "low": interval[0] if interval else None,
                "high": interval[1] if interval else None, "level": LEVEL,
                "source": self.source, "series_weight": self.series_weight,
                "curve_s_L": self.curve_s_L, "series_s_L": self.series_s_L,
                "floor_s_L": self.floor_s_L, "floored": self.floored,
                "residual_rho": self.residual_rho, "warnings": self.warnings}


def _lag_one(resid: np.ndarray) -> float:
    """Lag-one autocorrelation of residuals, clipped to [0, MAX_RHO]."""
    r = resid - resid.mean()
    denom = float(np.dot(r, r))
    if len(r) < 3 or denom == 0:
        return 0.0
    return float(min(max(np.dot(r[:-1], r[1:]) / denom, 0.0), MAX_RHO))


def _t975(dof: int) -> float:
    # Student-t quantile: scipy.special rather than scipy.stats, whose import costs 0.6 s
    # in every process that loads the pipeline.
    return float(special.stdtrit(max(dof, 1), 0.975))
