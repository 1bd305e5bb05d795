"""``make mutation``: mutmut over the science core, each module against its own tests.

Each module is mutated in its own copy of the work tree under ``runs/mutation/`` (mutmut 2
edits files in place, and tests run against the copy's sources through PYTHONPATH, with a
numba cache of its own). Each module starts afresh: mutmut 2 keeps a mutant's earlier status
when the tests change, so its cache is removed first. The scores go to
``mutation/scores.json``; docs/mutation.md quotes them with the survivors judged equivalent
(``mutation/equivalent.yaml``).

Usage: python mutation/run.py [MODULE_NAME ...]   (default: all, in the order below)
       python mutation/run.py --resume MODULE ...  (continue a stopped run; after new tests,
                                                  try only what was not killed)
       python mutation/run.py --table             (the Markdown table of docs/mutation.md)

While a run is going, do not call ``mutmut show`` in its work tree: mutmut 2 then re-reads the
file, which holds the current mutant, into its line table, and the run fails on its next
mutant.
"""

from __future__ import annotations

import ast
import json
import os
import shutil
import sqlite3
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RUNS = ROOT / "runs" / "mutation"
PACKAGES = ("analysis", "bags", "sim_node", "tracker_node")

#: name: (file, tests, functions to mutate or None for the whole file, numba JIT on).
#: With the JIT off (NUMBA_DISABLE_JIT=1) the kernels run as the Python they are written in,
#: which is fast enough for these tests and saves a compilation per mutant; footprint's tests
#: need the compiled kernel.
MODULES: dict[str, tuple[str, list[str], tuple[str, ...] | None, bool]] = {
    "cdr": ("bags/filament_lab_bags/cdr.py", ["tests/bags/test_cdr.py"], None, False),
    "clusters": ("analysis/filament_lab_analysis/clusters.py",
                 ["tests/analysis/test_clusters.py"], None, False),
    "growth": ("analysis/filament_lab_analysis/growth.py", ["tests/analysis/test_growth.py"],
               None, False),
    "conformation": ("analysis/filament_lab_analysis/conformation.py",
                     ["tests/analysis/test_conformation.py"], None, False),
    "forecast": ("analysis/filament_lab_analysis/forecast.py",
                 ["tests/analysis/test_forecast.py"], None, False),
    "spatial": ("analysis/filament_lab_analysis/spatial.py",
                ["tests/analysis/test_spatial.py", "tests/analysis/test_t_star.py"], None, False),
    "footprint": ("analysis/filament_lab_analysis/footprint.py",
                  ["tests/analysis/test_footprint.py"], None, True),
    # The JIT off, and without the two statistical tests (⟨s⟩ saturating, ⟨s⟩_L ∝ W²: 59 000
    # sweeps of L = 100), which take minutes as Python: with the JIT on, a compilation per
    # mutant made the run about three hours here. The exact tests stay.
    "sweeping": ("sim_node/filament_lab_sim/sweeping.py",
                 ["tests/sim_node/test_sweeping.py",
                  "--deselect=tests/sim_node/test_sweeping.py::test_mean_size_saturates",
                  "--deselect=tests/sim_node/test_sweeping.py::"
                  "test_long_time_size_grows_like_w_squared"], None, False),
    "reader": ("bags/filament_lab_bags/reader.py", ["tests/bags/test_reader.py",
                                       "tests/bags/test_reader_index.py",
                                       "tests/bags/test_reader_errors.py"], None, False),
    # The counting core: how much of a tracer each blob holds, and the counts from it. The
    # rest (masks, the frame's colours, placing centres) is OpenCV calls tested through
    # whole videos (tests/tracker_node/test_cameras.py), minutes a mutant.
    "segment": ("tracker_node/filament_lab_tracker/segment.py",
                ["tests/tracker_node/test_segment.py"],
                ("single_tracers", "_coverage", "blob_coverage", "constrained_counts"), False),
    "engine_forces": ("sim_node/filament_lab_sim/engine.py", ["tests/sim_node/test_forces.py"],
                      ("_wca", "_rows", "compute_forces", "total_energy"), False),
}


def _function_ranges(path: Path, names: tuple[str, ...]) -> list[list[int]]:
    tree = ast.parse(path.read_text())
    found = [[node.lineno, node.end_lineno] for node in tree.body
             if isinstance(node, ast.FunctionDef) and node.name in names]
    missing = set(names) - {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
    if missing:
        raise SystemExit(f"mutation: {path} has no function {sorted(missing)}")
    return found


def _copy_tree(dest: Path) -> None:
    files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=ROOT,
                           capture_output=True, text=True, check=True).stdout.split()
    for name in files:
        src = ROOT / name
        if src.is_file():
            target = dest / name
            target.parent.mkdir(parents=True, exist_ok=True)
            if not target.exists() or target.read_bytes() != src.read_bytes():
                shutil.copy2(src, target)


def _counts(work: Path) -> dict[str, int]:
    db = sqlite3.connect(work / ".mutmut-cache")
    rows = db.execute("SELECT status, COUNT(*) FROM Mutant GROUP BY status").fetchall()
    return {status: n for status, n in rows}


def _survivors(work: Path, env: dict[str, str], status: str) -> list[str]:
    """The diffs of the mutants with this mutmut status."""
    db = sqlite3.connect(work / ".mutmut-cache")
    ids = [r[0] for r in db.execute("SELECT id FROM Mutant WHERE status = ?", (status,))]
    diffs = []
    for i in ids:
        out = subprocess.run([sys.executable, "-m", "mutmut", "show", str(i)], cwd=work,
                             env=env, capture_output=True, text=True).stdout
        diffs.append("\n".join(line for line in out.splitlines()
                               if line.startswith(("+", "-", "@@")) and
                               not line.startswith(("+++", "---"))))
    return diffs


def run(name: str, *, resume: bool = False) -> dict[str, object]:
    """Mutate one module in its work tree. ``resume`` keeps mutmut's cache: a stopped run goes
    on where it was (the mutant it was on put back first), and after new tests only the
    survivors, timeouts and changed lines are tried again (mutmut 2 keeps every kill)."""
    path, tests, functions, jit = MODULES[name]
    work = RUNS / name
    work.mkdir(parents=True, exist_ok=True)
    for stale in work.rglob("*.py.bak"):  # a run killed mid-mutant: the original is the .bak
        shutil.move(stale, stale.with_suffix(""))
    if not resume:
        # mutmut 2 keeps a survivor's status when the tests change: a full run starts afresh.
        (work / ".mutmut-cache").unlink(missing_ok=True)
    _copy_tree(work)
    scope = {path: _function_ranges(ROOT / path, functions)} if functions else {}
    (work / "scope.json").write_text(json.dumps(scope))
    shutil.copy2(ROOT / "mutation" / "mutmut_config.py", work / "mutmut_config.py")
    env = {**os.environ, "PYTHONPATH": ":".join(str(work / p) for p in PACKAGES),
           "NUMBA_CACHE_DIR": str(work / ".numba-cache"), "PYTHONDONTWRITEBYTECODE": "1",
           "NUMBA_DISABLE_JIT": "0" if jit else "1"}
    shutil.copy2(ROOT / "mutation" / "pytest_killed_is_1.py", work / "pytest_killed_is_1.py")
    runner = (f"{sys.executable} pytest_killed_is_1.py -x -q -p no:cacheprovider -p no:xdist "
              + " ".join(tests))
    subprocess.run([sys.executable, "-m", "mutmut", "run", "--paths-to-mutate", path,
                    "--tests-dir", "tests", "--runner", runner, "--simple-output"],
                   cwd=work, env=env)
    return collect(name)


def collect(name: str) -> dict[str, object]:
    """The score of one module from the mutmut cache of its work tree."""
    path, tests, functions, jit = MODULES[name]
    work = RUNS / name
    env = {**os.environ, "PYTHONPATH": ":".join(str(work / p) for p in PACKAGES)}
    counts = _counts(work)
    killed = counts.get("ok_killed", 0)
    survived = counts.get("bad_survived", 0)
    # mutmut 2's "suspicious": the tests failed, but slower than twice the baseline (a loaded
    # machine, or a mutant that slows a kernel): killed. "timeout": they never finished, which
    # is not counted as killed.
    slow = counts.get("ok_suspicious", 0)
    timeout = counts.get("bad_timeout", 0)
    result = {"file": path, "tests": tests, "functions": list(functions or []), "jit": jit,
              "killed": killed, "killed_slowly": slow, "survived": survived,
              "timeout": timeout, "untested": counts.get("untested", 0),
              "skipped": counts.get("skipped", 0),
              "survivors": _survivors(work, env, "bad_survived"),
              "timeouts": _survivors(work, env, "bad_timeout")}
    print(f"{name}: {killed + slow} killed ({slow} slowly), {survived} survived, "
          f"{timeout} timed out")
    return result


def _equivalent() -> dict[str, list[dict[str, str]]]:
    """mutation/equivalent.yaml: per module, survivors judged equivalent (a substring of the
    mutant's '+' line, and why)."""
    import yaml

    path = ROOT / "mutation" / "equivalent.yaml"
    return (yaml.safe_load(path.read_text()) or {}) if path.exists() else {}


def table(scores: dict[str, dict]) -> str:
    """The Markdown table of docs/mutation.md: killed / (mutants − equivalent)."""
    equivalent = _equivalent()
    lines = ["| module | tests | mutants | killed (slowly) | survived | timed out | equivalent "
             "| score |", "|---|---|---|---|---|---|---|---|"]
    for name, r in scores.items():
        marks = equivalent.get(name, [])
        same = [d for d in r["survivors"]
                if any(m["plus"] in line for m in marks for line in d.splitlines()
                       if line.startswith("+"))]
        total = r["killed"] + r["killed_slowly"] + r["survived"] + r["timeout"]
        judged = total - len(same)
        killed = r["killed"] + r["killed_slowly"]
        scope = f" ({', '.join(r['functions'])})" if r["functions"] else ""
        files = [t for t in r["tests"] if not t.startswith("-")]
        dropped = len(r["tests"]) - len(files)
        tests = ", ".join(f"`{t}`" for t in files) + (f" ({dropped} deselected)" if dropped
                                                       else "")
        lines.append(f"| `{r['file']}`{scope} | {tests} | {total} "
                     f"| {killed} ({r['killed_slowly']}) | {r['survived'] - len(same)} "
                     f"| {r['timeout']} | {len(same)} | {100 * killed / judged:.0f} % |")
    return "\n".join(lines)


def main(argv: list[str]) -> int:
    if argv[:1] == ["--collect"]:  # rebuild scores.json entries from the work trees' caches
        scores_path = ROOT / "mutation" / "scores.json"
        scores = json.loads(scores_path.read_text()) if scores_path.exists() else {}
        for name in argv[1:]:
            scores[name] = collect(name)
        scores_path.write_text(json.dumps(scores, indent=1, ensure_ascii=False) + "\n")
        return 0
    if argv[:1] == ["--table"]:
        print(table(json.loads((ROOT / "mutation" / "scores.json").read_text())))
        return 0
    resume = argv[:1] == ["--resume"]
    names = argv[1:] if resume else argv
    names = names or list(MODULES)
    unknown = set(names) - set(MODULES)
    if unknown:
        print(f"mutation: unknown module {sorted(unknown)}; known: {', '.join(MODULES)}",
              file=sys.stderr)
        return 2
    scores_path = ROOT / "mutation" / "scores.json"
    for name in names:
        result = run(name, resume=resume)
        # Read again: another runner may have written other modules meanwhile.
        scores = json.loads(scores_path.read_text()) if scores_path.exists() else {}
        scores[name] = result
        scores_path.write_text(json.dumps(scores, indent=1, ensure_ascii=False) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
