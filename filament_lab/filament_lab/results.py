"""The paper's numbers from many runs: points and their seeds, intervals, the master curve.

Plain functions on :class:`Point` objects (no plotting), so that ``figures.json``,
``claims.md`` and the figures read the same numbers. Every interval here comes from the
scatter between runs (seeds, points), never from one run's frame-to-frame residuals:

- a point's value is the mean over its seeds, with the sample standard deviation and the
  95 % Student interval of the mean (:func:`seed_stats`);
- a fitted exponent gets the ordinary least-squares interval beside a bootstrap one that
  resamples points with all their seeds (:func:`power_law`): seeds of one point share the
  point's parameters, so resampling runs one by one would count them as independent evidence;
- a difference between two points is Welch's (:func:`difference`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["BOOTSTRAP_SAMPLES", "Point", "difference", "group_points", "power_law",
           "seed_stats"]

#: Bootstrap resamples of every interval; the generator is seeded, so figures.json repeats.
BOOTSTRAP_SAMPLES = 4000
#: Grid parameters that tell seeds of one point apart rather than points.
NOT_A_PARAMETER = ("seed", "record_every")


@dataclass(frozen=True)
class Point:
    """The runs of one set of parameters, one per seed.

    Attributes:
        key: The parameters that define the point (system, N, N_t, the grid's own).
        runs: Its runs (anything with ``record`` and ``params``: :class:`figures.Run`).
    """

    key: tuple[tuple[str, str], ...]
    runs: tuple[Any, ...]

    @property
    def label(self) -> str:
        """``N = 37, κ = 0.1`` style, from the key."""
        names = {"n_beads": "N", "kappa": "κ", "n_tracers": "N_t", "w": "w",
                 "arena_diameter": "D σ", "run": "run"}
        key = dict(self.key)
        return ", ".join(f"{names[k]} = {key[k]}" for k in names
                         if key.get(k) not in (None, "", "None"))

    def get(self, name: str) -> str | None:
        """The value of one parameter of the key, or None."""
        return dict(self.key).get(name)

    def values(self, read: Callable[[Any], float | None]) -> np.ndarray:
        """``read(run)`` for each run that has a value, shape (n,)."""
        out = [read(r) for r in self.runs]
        return np.array([v for v in out if v is not None and math.isfinite(v)], dtype=float)


def _key(run: Any) -> tuple[tuple[str, str], ...]:
    record = run.record
    params = {k: str(v) for k, v in run.params.items() if k not in NOT_A_PARAMETER}
    if not params:  # a report or a bag: a point of its own
        params = {"run": run.name}
    params.update(system=record.system, n_beads=str(record.n_beads),
                  n_tracers=str(record.n_tracers))
    if record.system != "toy":
        params["arena_diameter_m"] = f"{record.arena_diameter_m:.6g}"
    params["source"] = run.source
    return tuple(sorted(params.items()))


def group_points(runs: Sequence[Any]) -> list[Point]:
    """The runs grouped by their parameters (everything but the seed), in first-seen order."""
    groups: dict[tuple[tuple[str, str], ...], list[Any]] = {}
    for run in runs:
        groups.setdefault(_key(run), []).append(run)
    return [Point(key=k, runs=tuple(v)) for k, v in groups.items()]


def seed_stats(values: Sequence[float] | np.ndarray) -> dict[str, Any]:
    """Mean over seeds, sample standard deviation, standard error and the 95 % Student
    interval of the mean; the spread entries are None with one seed."""
    from scipy import stats

    x = np.asarray(values, dtype=float)
    x = x[np.isfinite(x)]
    n = len(x)
    if n == 0:
        return {"n": 0, "mean": None, "sd": None, "sem": None, "ci95": None}
    mean = float(x.mean())
    if n == 1:
        return {"n": 1, "mean": mean, "sd": None, "sem": None, "ci95": None}
    sd = float(x.std(ddof=1))
    sem = sd / math.sqrt(n)
    half = float(stats.t.ppf(0.975, n - 1)) * sem
    return {"n": n, "mean": mean, "sd": sd, "sem": sem, "ci95": [mean - half, mean + half]}


def difference(a: Sequence[float] | np.ndarray, b: Sequence[float] | np.ndarray
               ) -> dict[str, Any]:
    """mean(a) − mean(b) with Welch's 95 % interval; ``resolved`` when the interval excludes
    0. With fewer than two seeds on a side the interval is None and nothing is resolved."""
    from scipy import stats

    x, y = (np.asarray(v, dtype=float) for v in (a, b))
    x, y = x[np.isfinite(x)], y[np.isfinite(y)]
    if not len(x) or not len(y):
        return {"difference": None, "ci95": None, "resolved": False, "n": [len(x), len(y)]}
    diff = float(x.mean() - y.mean())
    if len(x) < 2 or len(y) < 2 or (np.ptp(x) == 0 and np.ptp(y) == 0):
        return {"difference": diff, "ci95": None, "resolved": False, "n": [len(x), len(y)]}
    interval = stats.ttest_ind(x, y, equal_var=False).confidence_interval(0.95)
    low, high = float(interval.low), float(interval.high)
    return {"difference": diff, "ci95": [low, high], "resolved": low > 0 or high < 0,
            "n": [len(x), len(y)]}


def power_law(x: np.ndarray, y: np.ndarray, groups: np.ndarray | None = None, *,
              samples: int = BOOTSTRAP_SAMPLES, seed: int = 0) -> dict[str, Any] | None:
    """Least-squares fit of y = a x^b in log-log over runs, with two 95 % intervals of b.

    Args:
        x: One value per run, shape (n,); non-positive or non-finite pairs are dropped.
        y: The values of y at ``x``, shape (n,).
        groups: The point of each run, shape (n,): the bootstrap draws points with all their
            runs; None treats each run as its own point.
        samples: Bootstrap resamples.
        seed: The bootstrap generator's seed.

    Returns:
        ``exponent``, ``exponent_err`` and ``exponent_ci95`` (Student's t over runs),
        ``exponent_ci95_bootstrap`` (the 2.5 and 97.5 percentiles over resampled points; None
        with fewer than three points), ``prefactor``, ``r2``, ``n`` (runs), ``n_points``; None
        with fewer than three runs or one x.
    """
    from scipy import stats

    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    g = np.arange(len(x)) if groups is None else np.asarray(groups)
    keep = (x > 0) & (y > 0) & np.isfinite(x) & np.isfinite(y)
    x, y, g = x[keep], y[keep], g[keep]
    if len(x) < 3 or np.ptp(np.log(x)) == 0:
        return None
    lx, ly = np.log(x), np.log(y)
    fit = stats.linregress(lx, ly)
    half = float(stats.t.ppf(0.975, len(x) - 2)) * fit.stderr
    labels = np.unique(g)
    members = [np.nonzero(g == label)[0] for label in labels]
    boot = None
    if len(labels) >= 3:
        rng = np.random.default_rng(seed)
        slopes = []
        for _ in range(samples):
            pick = np.concatenate([members[i] for i in rng.integers(0, len(labels),
                                                                     len(labels))])
            if np.ptp(lx[pick]) > 0:
                slopes.append(np.polyfit(lx[pick], ly[pick], 1)[0])
        boot = [float(v) for v in np.percentile(slopes, [2.5, 97.5])]
    return {"exponent": float(fit.slope), "exponent_err": float(fit.stderr),
            "exponent_ci95": [float(fit.slope - half), float(fit.slope + half)],
            "exponent_ci95_bootstrap": boot, "prefactor": float(np.exp(fit.intercept)),
            "r2": float(fit.rvalue**2), "n": int(len(x)), "n_points": int(len(labels))}
