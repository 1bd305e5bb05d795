"""``filament-lab figures``: the paper's results from sweeps, reprocessed reports and bags.

Inputs, any mix:
- a sweep folder (``sweep.csv`` inside): every finished run, each read from its
  ``NAME/report/summary.json`` (or its row, for the sweeping model);
- a report folder (``summary.json`` inside, from ``filament-lab reprocess``);
- a bag (rosbag2 directory or ``.mcap``), reprocessed on the way.

Runs of one set of parameters are the seeds of one point (:mod:`filament_lab.results`): a
point is drawn as the mean over its seeds with their standard deviation, and every interval
comes from the scatter between runs. Fits take only saturated runs. Unsaturated runs count
(as the level they reached, in the orderings and the list of open points) when they ran to
their sweep's ``max_duration``; shorter unsaturated runs (a calibration sweep's) are left out
unless ``--include-unsaturated``.

Outputs in ``--out`` (numbers from :mod:`filament_lab.measure`):
- ``fig3_s_norm_vs_lp.png``: ⟨s̃⟩_L = s_L / N_t against ℓ_p/ℓ_c, one colour per N;
- ``tau_over_t_star.png``: τ/t* (t* the paper's passage) against ℓ_p/ℓ_c and ℓ_c/D under four
  readings of τ, with the paper's ≈ 35;
- ``fig4_master_curve.png``: ⟨s̃⟩_L against W/D, the fitted power law with its bootstrap
  interval, W², and the sweeping model;
- ``collapse_n_tracers.png``: s_L and ⟨s̃⟩_L against ℓ_p/ℓ_c, one colour per N_t (SI Fig. S5);
- ``mean_radius.png``: ⟨r⟩(t)/R of every saturated run, with the measured uniform start, the
  paper's 2/3 and full centralisation;
- ``psd_windows.png``: P(s) in the paper's three windows for one run (``--run``);
- ``table_s2.csv`` and ``table_s2.md``: the P(s) exponents per window, system and link factor;
- ``figures.json``: every number with its interval and the runs it rests on;
- ``claims.md``: the paper's claims, with their line numbers, beside the measured values and a
  stated verdict rule (:mod:`filament_lab.claims`);
- ``master_curve.json``: the master curve ⟨s̃⟩_L(W/D) as
:class:`filament_lab_analysis.forecast.MasterCurve`
  reads it, for the live forecast (``sweeps/make_master_curve.py`` packages the committed one);
- ``forecast_error.png``, ``.csv`` and ``.md`` (and ``forecast_runs.csv``): the forecast's error
  against each run's final s_L as a function of the elapsed t/t*, leave-one-point-out.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from filament_lab_analysis.summary import RunSummary
from filament_lab_bags.values import is_real, is_whole

from .figure_registry import FiguresError


@dataclass(frozen=True)
class Run:
    """One run as the figures use it.

    Attributes:
        name: The run's name (its sweep folder name, or the report's / bag's folder name).
        source: The input it came from.
        record: Its scalars.
        summary: Its whole summary.json (P(s) windows, the growth fit), or None (sweeping-model
            rows).
        timeseries: Its timeseries.csv, or None.
        params: Its grid values (sweep rows: kappa, n_beads, …), else empty.
        long_enough: Not saturated, but run to its sweep's ``max_duration``: its level reached
            is the honest lower bound of its plateau.
    """

    name: str
    source: str
    record: RunSummary
    summary: dict[str, Any] | None
    timeseries: Path | None
    params: dict[str, str]
    long_enough: bool = False

    @property
    def s_L_lower(self) -> float | None:
        """s_L if saturated, else the unsaturated fit's value (a lower bound), else None."""
        if self.record.s_L is not None:
            return self.record.s_L
        growth = (self.summary or {}).get("growth") or {}
        value = growth.get("s_L")
        return float(value) if isinstance(value, (int, float)) and value > 0 else None


def _report_run(folder: Path, *, name: str, source: str, params: dict[str, str]) -> Run:
    try:
        summary = json.loads((folder / "summary.json").read_text())
    except (OSError, ValueError) as err:
        raise FiguresError(f"{folder}/summary.json: unreadable ({err})") from None
    if not isinstance(summary, dict):
        raise FiguresError(f"{folder}/summary.json: not a reprocess summary (a JSON mapping)")
    _check_psd(summary.get("psd"), f"{folder}/summary.json")
    _check_nested(summary, f"{folder}/summary.json")
    series = folder / "timeseries_thin.csv"  # a committed sweep's (sweep_run.thin_timeseries)
    if not series.is_file():
        series = folder / "timeseries.csv"
    return Run(name=name, source=source, record=_record(summary, f"{folder}/summary.json"),
               summary=summary, timeseries=series if series.is_file() else None, params=params)


#: Largest scalar of a run that the figures take: no length, time or rate in SI units, nor
#: a cluster size, comes near it; 1e308 is a damaged file.
MAX_VALUE = 1e30


def _record(values: dict[str, Any], where: str) -> RunSummary:
    try:
        record = RunSummary.from_dict(values)
    except (ValueError, TypeError, OverflowError) as err:
        raise FiguresError(f"{where}: {err}") from None
    for name, value in record.to_dict().items():
        if isinstance(value, float) and not math.isfinite(value):
            raise FiguresError(f"{where}: {name} is {value}, not a finite number")
        if is_real(value) and value < 0:
            raise FiguresError(f"{where}: {name} is {value}; no run has a negative {name}")
        if is_real(value) and value > MAX_VALUE:  # matplotlib overflows on such axes
            raise FiguresError(f"{where}: {name} is {value:g}, past any run's (at most "
                               f"{MAX_VALUE:g} in SI units)")
    if not record.n_frames >= 1:  # what reprocess and the sweeps always write
        raise FiguresError(f"{where}: not a run's summary (n_frames is missing or 0)")
    return record


def _is_sweep(path: Path) -> bool:
    """Whether ``path`` is a sweep folder (it has a sweep.csv)."""
    return (path / "sweep.csv").is_file()


def _bag_of(summary_json: Path) -> Path | None:
    """The bag a reprocess summary was computed from, resolved (None if unreadable)."""
    try:
        bag = json.loads(summary_json.read_text()).get("bag")
        return Path(bag).resolve() if isinstance(bag, str) and bag else None
    except (OSError, ValueError, AttributeError):
        return None


def _check_nested(summary: dict[str, Any], where: str) -> None:
    """The parts of a summary beyond its scalars that the figures read: the growth fit (null
    or a mapping of numbers and nulls) and the W windows (null or lists of numbers)."""
    growth = summary.get("growth")
    if growth is not None and not (isinstance(growth, dict) and all(
            growth.get(k) is None or is_real(growth.get(k)) for k in ("s_L", "k_eff"))):
        raise FiguresError(f"{where}: growth is damaged (null, or a mapping with the numbers "
                           "s_L and k_eff)")
    for key in ("W_distribution_m", "W_window_end_s"):
        value = summary.get(key)
        if value is not None and not (isinstance(value, list)
                                      and all(is_real(v) for v in value)):
            raise FiguresError(f"{where}: {key} is damaged (null, or a list of numbers)")


def _check_psd(psd: Any, where: str) -> None:
    """The P(s) windows of a summary as reprocess writes them: each null, or a mapping with
    the window's start and end (s), the cluster counts by size (whole numbers ≥ 0; a committed
    sweep's thinned summaries leave them out) and the fit (null or its numbers)."""
    if psd is None:
        return
    if not isinstance(psd, dict):
        raise FiguresError(f"{where}: psd is not a mapping of windows")
    for window, entry in psd.items():
        if entry is None:
            continue
        if not isinstance(entry, dict):
            raise FiguresError(f"{where}: psd window {window!r} is not a mapping")
        counts = entry.get("counts")
        times = [entry.get(k) for k in ("t_from_s", "t_to_s")]
        if counts is not None and not (
                isinstance(counts, list)
                and all(is_whole(c) and c >= 0 for c in counts)
                and all(is_real(t) for t in times)):
            raise FiguresError(f"{where}: psd window {window!r} is damaged (counts must be whole "
                               "numbers, t_from_s and t_to_s numbers)")
        fit = entry.get("fit")
        if fit is not None and not (isinstance(fit, dict) and all(
                is_real(fit.get(k)) for k in ("gamma", "inv_s_star"))):
            raise FiguresError(f"{where}: psd window {window!r} has a damaged fit (gamma and "
                               "inv_s_star must be numbers)")


def _number(text: Any) -> float | None:
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def _sweep_config(path: Path) -> tuple[set[str] | None, float | None, dict[str, str]]:
    """A sweep folder's grid keys plus ``seed`` (what tells its runs apart), its
    ``until_plateau.max_duration`` (τ̃) and its fixed ``set`` values (a parameter of every run:
    κ of a sweep over N_t), from sweep.json; None and {} where it does not say."""
    try:
        config = json.loads((path / "sweep.json").read_text())["config"]
        grid = {*config["grid"], "seed"}
        fixed = {str(k): str(v) for k, v in (config.get("set") or {}).items()
                 if k != "record_every"}
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return None, None, {}
    cap = (config.get("until_plateau") or {}).get("max_duration") \
        if isinstance(config.get("until_plateau"), dict) else None
    return grid, float(cap) if cap is not None and is_real(cap) else None, fixed


def load_runs(paths: list[Path], *, work: Path) -> list[Run]:
    """Every run of the inputs (sweep folders, report folders, bags).

    Raises:
        FiguresError: An input is none of these.
    """
    from filament_lab_analysis.reprocess import reprocess

    runs: list[Run] = []
    for k, path in enumerate(paths):
        if (path / "sweep.csv").is_file():
            try:
                with (path / "sweep.csv").open(encoding="utf-8") as stream:
                    rows = list(csv.DictReader(stream))
            except (UnicodeDecodeError, csv.Error) as err:
                raise FiguresError(f"{path}/sweep.csv: not a sweep table ({err})") from None
            if rows and "name" not in rows[0]:
                raise FiguresError(f"{path}/sweep.csv: not a sweep table (no name column)")
            grid, cap, fixed = _sweep_config(path)
            for line, row in enumerate(rows, start=2):
                if not row.get("name") or None in row or None in row.values():
                    raise FiguresError(f"{path}/sweep.csv, line {line}: not a row of the sweep "
                                       "table (a name and one value per column)")
                report = path / row["name"] / "report"
                params = {**fixed, **{key: value for key, value in row.items() if key not in
                                      RunSummary.names() and (grid is None or key in grid)}}
                ran = _number(row.get("duration_tau"))
                long_enough = cap is not None and ran is not None and ran >= cap
                if (report / "summary.json").is_file():
                    runs.append(dataclasses.replace(
                        _report_run(report, name=row["name"], source=str(path), params=params),
                        long_enough=long_enough))
                else:
                    series = path / row["name"] / "timeseries.csv"
                    runs.append(Run(name=row["name"], source=str(path),
                                    record=_record(row, f"{path}/sweep.csv, {row['name']}"),
                                    summary=None,
                                    timeseries=series if series.is_file() else None,
                                    params=params))
        elif (path / "summary.json").is_file():
            runs.append(_report_run(path, name=path.name, source=str(path), params={}))
        elif path.suffix == ".mcap" or (path / "metadata.yaml").is_file() or (
                path.is_dir() and list(path.glob("*.mcap"))):
            out = work / f"bag{k}"
            reprocess(path, out, progress=False, report=False)
            runs.append(_report_run(out, name=path.name, source=str(path), params={}))
        elif not path.exists():
            raise FiguresError(f"{path}: no such file or directory")
        else:
            raise FiguresError(f"{path}: not a sweep folder (sweep.csv), a report folder "
                               "(summary.json) or a bag")
    if not runs:
        raise FiguresError("the inputs hold no finished run")
    return runs


@dataclass(frozen=True)
class Reading:
    """One run read under another rule (``sweeps/make_readings.py``): its scalars and P(s)."""

    name: str
    sweep: str
    reading: str
    record: RunSummary
    summary: dict[str, Any]


def load_readings(folder: Path) -> list[Reading]:
    """Every ``SWEEP/RUN/READING.json`` under ``folder``.

    Raises:
        FiguresError: ``folder`` holds none, or one is not a reading.
    """
    found = []
    for path in sorted(folder.glob("*/*/*.json")):
        try:
            values = json.loads(path.read_text())
            record = RunSummary.from_dict(values)
        except (OSError, ValueError, TypeError) as err:
            raise FiguresError(f"{path}: not a reading of make_readings.py ({err})") from None
        _check_psd(values.get("psd"), str(path))
        found.append(Reading(name=path.parent.name, sweep=path.parent.parent.name,
                             reading=path.stem, record=record, summary=values))
    if not found:
        raise FiguresError(f"--readings {folder}: no SWEEP/RUN/READING.json inside")
    return found


def _why_left_out(run: Run) -> str:
    """Why ``draw`` leaves a run out (``--include-unsaturated`` takes it)."""
    reason = ((run.summary or {}).get("growth") or {}).get("reason") or "not saturated"
    ran = run.record.duration_s
    return (f"⟨s⟩(t) not saturated ({reason}) and stopped before its sweep's max_duration"
            + (f", at {ran:.4g} s" if ran else ""))


def draw(runs: list[Run], out: Path, *, chosen: str | None = None,
         inputs: list[str] | None = None, include_unsaturated: bool = False,
         kinematics: list[Run] | None = None,
         readings: list[Reading] | None = None) -> dict[str, Any]:
    """Write every figure, Table S2, figures.json and claims.md into ``out``; returns
    figures.json.

    Args:
        runs: The runs of the inputs.
        out: The output folder (exists).
        chosen: The run whose P(s) windows are drawn.
        inputs: The inputs' names, for figures.json.
        include_unsaturated: Also draw runs that have not saturated (open markers at the level
            reached); they never enter a fit.
        kinematics: Finely sampled reruns (``--kinematics``) whose t* readings stand in for
            the runs' own where a summary lacks them (same N, κ, N_t and seed).
        readings: Runs read under the paper's other windows of W and link rules
            (``--readings``, ``sweeps/make_readings.py``).
    """
    from . import claims, measure
    from .figure_registry import FIGURES, Inputs
    from .results import group_points

    used = [r for r in runs if r.record.saturated or r.long_enough or include_unsaturated]
    inputs_ = Inputs(runs=runs, used=used, points=group_points(used), out=out,
                     kinematics=kinematics or [], readings=readings or [], chosen=chosen,
                     include_unsaturated=include_unsaturated)
    result: dict[str, Any] = {
        "inputs": inputs or [],
        "include_unsaturated": include_unsaturated,
        "runs": [{"name": r.name, "source": r.source, **r.record.row()} for r in runs],
        "left_out": [{"name": r.name, "source": r.source, "reason": _why_left_out(r)}
                     for r in runs if r not in used]}
    for key, figure in FIGURES:
        result[key] = figure(inputs_, result)
    result = json.loads(json.dumps(measure.finite(result)))
    (out / "figures.json").write_text(json.dumps(result, indent=2) + "\n")
    claims.write(result, out / "claims.md")
    return result


def figures(paths: list[Path], out: Path, *, force: bool = False,
            run: str | None = None, include_unsaturated: bool = False,
            kinematics: list[Path] | None = None,
            readings: Path | None = None) -> dict[str, Any]:
    """Read the inputs and draw everything into ``out`` (refused if it exists, unless
    ``force``); returns figures.json. ``kinematics``: sweep folders of finely sampled reruns
    whose t* readings stand in where a run's summary lacks them (:func:`draw`)."""
    from filament_lab_bags.writer import prepare_output, refuse_existing

    keep = tuple(paths)
    refuse_existing(out, force=force, keep=keep, kind="folder", marker="figures.json")
    resolved = [p.resolve() for p in paths]
    if len(set(resolved)) < len(resolved):
        raise FiguresError("an input is named twice: its runs would count twice in the fits")
    bag_of = {p: _bag_of(p / "summary.json") if (p / "summary.json").is_file() else None
              for p in resolved}  # each report's bag, read once
    for path, inside in ((p, q) for p in resolved for q in resolved if p != q):
        if _is_sweep(inside) and inside in path.parents:
            raise FiguresError(f"{path} is a run of the sweep {inside}, which is an input too: "
                               "its run would count twice in the fits")
        if bag_of[path] is not None and bag_of[path] == inside:
            raise FiguresError(f"{path} is the reprocess output of the bag {inside}, which is "
                               "an input too: the run would count twice in the fits")
    reports: dict[Path, Path] = {}
    for path in resolved:  # a report copied under another name is the same run
        bag = bag_of[path]
        if bag is not None and bag in reports:
            raise FiguresError(f"{reports[bag]} and {path} are reports of the same bag {bag}: "
                               "its run would count twice in the fits")
        if bag is not None:
            reports[bag] = path
    work = Path(tempfile.mkdtemp(prefix="figures-"))
    try:
        runs = load_runs(paths, work=work)
        fine = load_runs(list(kinematics), work=work) if kinematics else []
        read = load_readings(readings) if readings is not None else []
        staging = work / "out"
        staging.mkdir()
        result = draw(runs, staging, chosen=run, inputs=[str(p) for p in paths],
                      include_unsaturated=include_unsaturated, kinematics=fine, readings=read)
        if kinematics or readings is not None:
            result["kinematics"] = [str(p) for p in kinematics or []]
            result["readings"] = None if readings is None else str(readings)
            (staging / "figures.json").write_text(json.dumps(result, indent=2) + "\n")
        prepare_output(out, force=force, keep=keep, kind="folder", marker="figures.json")
        shutil.copytree(staging, out)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return result
