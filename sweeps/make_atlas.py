"""The robot design atlas from its sweep: each design's s_L, s̃_L, W/D and τ/t* with the
scatter of its seeds, beside the paper's qualitative ranking (.tex lines 181–183, 222).

    python sweeps/make_atlas.py [sweeps/atlas] [--out sweeps/atlas]

Reads ``sweep.csv`` of a sweep over presets (``sweeps/atlas.yaml``) and writes
``atlas.csv`` (one row per design) and ``atlas.md`` (the table and each claim of the paper
with its verdict). A design is compared with the linear chain by Welch's 95 % interval of the
difference of the seeds' means (filament_lab.results.difference); a claim holds when that
interval lies on the claimed side of 0, fails when it lies on the other, and is not resolved
otherwise. Only saturated runs enter s_L, s̃_L and τ/t*; W/D is every finished run's.
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

from filament_lab.results import difference, seed_stats

#: The paper's claims about the atlas: (design, quantity, sign against the linear chain,
#: the paper's words as printed, its line in the .tex).
CLAIMS = (
    ("atlas_split_tail", "W_over_D", +1,
     "increases the effective footprint via a rear branch", 181),
    ("atlas_snake_heavy", "W_over_D", +1, "dynamically broadens the swept area", 182),
    ("atlas_snake_slow", "W_over_D", +1, "effectively increases its footprint width", 222),
    ("atlas_starfish", "s_L", -1, "fail to collect particles effectively", 181),
)
QUANTITIES = ("s_L", "s_norm_L", "W_over_D", "tau_over_t_star")
BASELINE = "atlas_linear"


def _float(text: str) -> float | None:
    try:
        value = float(text)
    except (TypeError, ValueError):
        return None
    return value if value == value else None


def load(folder: Path) -> dict[str, list[dict[str, str]]]:
    """The finished runs of the sweep by design (its ``preset`` column)."""
    with (folder / "sweep.csv").open() as stream:
        rows = list(csv.DictReader(stream))
    if rows and "preset" not in rows[0]:
        raise SystemExit(f"{folder}/sweep.csv has no preset column: not a sweep over presets")
    designs: dict[str, list[dict[str, str]]] = {}
    for row in rows:
        designs.setdefault(row["preset"], []).append(row)
    return designs


def values(rows: list[dict[str, str]], quantity: str) -> list[float]:
    """The runs' values of a quantity; the saturated runs' only, but for W/D."""
    keep = [r for r in rows if quantity == "W_over_D" or r.get("saturated") == "True"]
    return [v for v in (_float(r.get(quantity, "")) for r in keep) if v is not None]


def summarise(designs: dict[str, list[dict[str, str]]]) -> list[dict[str, object]]:
    """One row per design: runs, saturated runs, and mean, sd and 95 % interval of each
    quantity over the seeds."""
    table = []
    for name, rows in designs.items():
        row: dict[str, object] = {"design": name, "runs": len(rows),
                                  "saturated": sum(r.get("saturated") == "True" for r in rows)}
        for quantity in QUANTITIES:
            stats = seed_stats(values(rows, quantity))
            row[quantity] = stats
        table.append(row)
    return table


def verdicts(designs: dict[str, list[dict[str, str]]]) -> list[dict[str, object]]:
    """Each claim of the paper against the linear chain, with Welch's interval."""
    out = []
    for design, quantity, sign, words, line in CLAIMS:
        if design not in designs or BASELINE not in designs:
            out.append({"design": design, "quantity": quantity, "words": words, "line": line,
                        "difference": None, "verdict": "not measured"})
            continue
        d = difference(values(designs[design], quantity), values(designs[BASELINE], quantity))
        ci = d["ci95"]
        if ci is None:
            verdict = "not resolved (fewer than two seeds a side)"
        elif (ci[0] > 0 if sign > 0 else ci[1] < 0):
            verdict = "holds"
        elif (ci[1] < 0 if sign > 0 else ci[0] > 0):
            verdict = "fails: the other way"
        else:
            verdict = "not resolved by the seeds"
        out.append({"design": design, "quantity": quantity, "words": words, "line": line,
                    "difference": d, "verdict": verdict})
    return out


def _cell(stats: dict[str, object]) -> str:
    if not stats["n"]:
        return "—"
    mean, sd = stats["mean"], stats["sd"]
    return f"{mean:.3g}" + (f" ± {sd:.2g}" if sd is not None else "") + f" ({stats['n']})"


def write(table: list[dict[str, object]], claims: list[dict[str, object]], out: Path) -> None:
    with (out / "atlas.csv").open("w", newline="") as stream:
        writer = csv.writer(stream, lineterminator="\n")
        writer.writerow(["design", "runs", "saturated",
                         *(f"{q}_{s}" for q in QUANTITIES for s in ("mean", "sd", "n"))])
        for row in table:
            writer.writerow([row["design"], row["runs"], row["saturated"],
                             *(row[q][s] for q in QUANTITIES for s in ("mean", "sd", "n"))])
    lines = ["# The robot design atlas in the simulator", "",
             "Generated by `python sweeps/make_atlas.py` from `sweeps/atlas/sweep.csv` "
             "(`sweeps/atlas.yaml`). Each cell: mean ± sd over seeds (how many); s_L, s̃_L and "
             "τ/t* over saturated runs only, W/D over every finished run.", "",
             "| design | runs | saturated | s_L | s̃_L = s_L/N_t | W/D | τ/t* |",
             "|---|---|---|---|---|---|---|"]
    for row in table:
        lines.append(f"| {row['design']} | {row['runs']} | {row['saturated']} | "
                     + " | ".join(_cell(row[q]) for q in QUANTITIES) + " |")
    lines += ["", "## The paper's ranking", "",
              "Against the linear chain (`atlas_linear`): Welch's 95 % interval of the "
              "difference of the seeds' means; a claim holds when the interval lies on its "
              "side of 0.", "",
              "| claim | line | quantity | design − linear (95 %) | verdict |",
              "|---|---|---|---|---|"]
    for c in claims:
        d = c["difference"]
        diff = "—" if d is None or d["difference"] is None else (
            f"{d['difference']:+.3g}" + (f" ({d['ci95'][0]:+.3g} … {d['ci95'][1]:+.3g})"
                                          if d["ci95"] else ""))
        lines.append(f"| {c['words']} ({c['design']}) | {c['line']} | {c['quantity']} | "
                     f"{diff} | {c['verdict']} |")
    (out / "atlas.md").write_text("\n".join(lines) + "\n", encoding="utf-8")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweep", nargs="?", type=Path, default=Path("sweeps/atlas"))
    parser.add_argument("--out", type=Path, default=None, help="folder (default: the sweep's)")
    args = parser.parse_args(argv)
    if not (args.sweep / "sweep.csv").is_file():
        print(f"make_atlas: {args.sweep}/sweep.csv not found (run filament-lab sweep "
              "sweeps/atlas.yaml first)", file=sys.stderr)
        return 2
    designs = load(args.sweep)
    out = args.out or args.sweep
    write(summarise(designs), verdicts(designs), out)
    print(f"{sum(map(len, designs.values()))} runs of {len(designs)} designs -> {out}/atlas.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
