"""Pages the documentation site generates at build time (mkdocs-gen-files), so they cannot drift:

- ``reference/cli.md``: every ``filament-lab`` subcommand's ``--help``, from the argparse
  parsers the command line itself builds;
- ``reference/nodes.md``: every node's parameter table, from the same ``Param`` rows the nodes
  declare (``ros2 param describe`` shows the same words);
- ``reference/api/*.md``: one mkdocstrings page per module of the five packages;
- ``changelog.md``: CHANGELOG.md as it is; ``figures/*.png``: the committed figures;
- ``validation.md``: the paper comparison, the forecast's error and Table S2 from the
  committed ``sweeps/figures``, the committed benchmark outputs (``bench/results``), and the
  mutation scores from ``mutation/scores.json``.

Run by ``mkdocs build`` (``make docs``); it imports the work tree's packages.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import mkdocs_gen_files

ROOT = Path(__file__).resolve().parent.parent
# The work tree's sources, not an older install in the venv (the API pages read them too).
sys.path[:0] = [str(ROOT / name) for name in ("bags", "analysis", "sim_node", "tracker_node",
                                              "filament_lab")]
PACKAGES = {"filament_lab_bags": ROOT / "bags" / "filament_lab_bags",
            "filament_lab_analysis": ROOT / "analysis" / "filament_lab_analysis",
            "filament_lab_sim": ROOT / "sim_node" / "filament_lab_sim",
            "filament_lab_tracker": ROOT / "tracker_node" / "filament_lab_tracker",
            "filament_lab": ROOT / "filament_lab" / "filament_lab"}


def _help(parser: argparse.ArgumentParser) -> str:
    return parser.format_help().replace("```", "'''")


def cli_page() -> str:
    from filament_lab.cli import build_parser

    parser = build_parser()
    parts = ["# Command-line reference", "",
             "Generated from the parsers of `filament-lab` at build time: what `--help` prints.",
             "", "```text", _help(parser), "```", ""]
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    for name, command in sub.choices.items():
        parts += [f"## `filament-lab {name}`", "", "```text", _help(command), "```", ""]
    return "\n".join(parts)


def nodes_page() -> str:
    from filament_lab_analysis.node import PARAMETERS as ANALYSIS
    from filament_lab_bags.params import markdown_table
    from filament_lab_bags.recorder import PARAMETERS as RECORDER
    from filament_lab_bags.replay import PARAMETERS as REPLAY
    from filament_lab_sim.node import parameters
    from filament_lab_tracker.node import PARAMETERS as TRACKER

    nodes = [("filament_lab_sim", "sim_node", parameters("paper"),
              "Engine rows default to the preset's values (here `paper`); the engine's rows "
              "are fixed at start-up."),
             ("filament_lab_analysis", "analysis_node", ANALYSIS, ""),
             ("filament_lab_tracker", "tracker_node", TRACKER, ""),
             ("filament_lab_bags", "recorder", RECORDER, ""),
             ("filament_lab_bags", "replay", REPLAY, "")]
    parts = ["# Node reference", "",
             "Generated at build time from the parameter table each node declares "
             "(`filament_lab_bags.params.Param`): the same rows give `ros2 param describe` "
             "its description, "
             "range and read-only, and check the start value and every `ros2 param set` with "
             "one message. Topics: [the topic contract](../contract.md).", ""]
    for package, exe, table, note in nodes:
        parts += [f"## `{exe}`", "", f"`ros2 run {package} {exe} --ros-args -p NAME:=VALUE`",
                  "", *([note, ""] if note else []), markdown_table(table), ""]
    return "\n".join(parts)


def api_pages() -> dict[str, str]:
    pages = {}
    for package, folder in PACKAGES.items():
        modules = sorted(p.stem for p in folder.glob("*.py") if not p.stem.startswith("_"))
        body = [f"# `{package}`", "", f"::: {package}", "    options:",
                "      members: false", ""]
        for module in modules:
            body += [f"## `{package}.{module}`", "", f"::: {package}.{module}", ""]
        pages[f"reference/api/{package}.md"] = "\n".join(body)
    return pages


def _mutation_table() -> str:
    import importlib.util

    spec = importlib.util.spec_from_file_location("mutation_run", ROOT / "mutation" / "run.py")
    assert spec is not None and spec.loader is not None
    run = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(run)
    return run.table(json.loads((ROOT / "mutation" / "scores.json").read_text()))


def _benchmarks() -> list[str]:
    """The committed benchmark outputs (bench/results): each JSON run's scalars as a table,
    each text output as it was printed."""
    parts: list[str] = []
    for path in sorted((ROOT / "bench" / "results").iterdir()):
        parts += [f"### `bench/results/{path.name}`", ""]
        if path.suffix == ".json":
            result = json.loads(path.read_text())
            for run in result.get("runs", []):
                scalars = {k: v for k, v in run.items()
                           if isinstance(v, (int, float, str, bool)) or v is None}
                parts += ["| quantity | value |", "|---|---|",
                          *(f"| `{k}` | {v:.4g} |" if isinstance(v, float) else f"| `{k}` | {v} |"
                            for k, v in scalars.items()), ""]
        else:
            parts += ["```text", path.read_text().rstrip(), "```", ""]
    return parts


def validation_page() -> str:
    figures = ROOT / "sweeps" / "figures"
    parts = ["# Validation", "",
             "Generated at build time from the committed data: `sweeps/figures/` (made by "
             "`filament-lab figures` from the committed sweeps) and `mutation/scores.json` "
             "(made by `make mutation`). Nothing on this page is typed by hand.", "",
             "## The paper's claims, measured", "", (figures / "claims.md").read_text()
             .split("\n", 2)[2], "",
             "## Figures", "", *[f"![{png.stem}](figures/{png.name})" for png in
                                 sorted(figures.glob("*.png"))], "",
             "## Table S2: the P(s) exponents", "", (figures / "table_s2.md").read_text(), "",
             "## The forecast's error", "", (figures / "forecast_error.md").read_text(), "",
             "## Benchmark outputs", "",
             "What `bench/` wrote and committed (`make bench` prints the speed ratios, each "
             "against a baseline measured in the same run).", "", *_benchmarks(),
             "## Mutation scores", "",
             "Each module of the science core mutated by mutmut against its own tests "
             "(`make mutation`); equivalent mutants are named with the reason in "
             "`mutation/equivalent.yaml`.", "", _mutation_table(), ""]
    return "\n".join(parts) + "\n"


for path, text in {"reference/cli.md": cli_page(), "reference/nodes.md": nodes_page(),
                   "validation.md": validation_page(), **api_pages(),
                   "changelog.md": (ROOT / "CHANGELOG.md").read_text()}.items():
    with mkdocs_gen_files.open(path, "w") as out:
        out.write(text)
for png in sorted((ROOT / "sweeps" / "figures").glob("*.png")):
    with mkdocs_gen_files.open(f"figures/{png.name}", "wb") as out:
        out.write(png.read_bytes())
