"""The ``filament-lab`` command line.

Following ros2cli, each package registers its subcommands through the entry-point group
``filament_lab.commands`` (a callable taking the argparse subparsers), so this dispatcher imports
none of them. Every :class:`~filament_lab_bags.errors.FilamentLabError` becomes one line on stderr
and exit 2.
It lives in the workflows package, on top of the others, so that ``bags`` (the contract) holds
no command line.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from importlib.metadata import entry_points

from filament_lab_bags.errors import FilamentLabError

GROUP = "filament_lab.commands"
ORDER = ("sim", "toy", "track", "calibrate", "reprocess", "compare", "sweep", "figures")

DESCRIPTION = """\
filament-lab: active filaments collecting particles (simulation, tracking, analysis).

Units: bags and reports are SI (metres, seconds). The Brownian-dynamics simulator works in
bead diameters σ and Brownian times τ̃ = σ²γ/kT and converts through length_unit_m and
time_unit_s; the sweeping model works in grid cells and sweeps.
"""


class ArgumentParser(argparse.ArgumentParser):
    """argparse with a one-line error (no usage dump) and exit status 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def build_parser() -> ArgumentParser:
    """The parser with every registered subcommand."""
    parser = ArgumentParser(
        prog="filament-lab",
        description=DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    from filament_lab_bags import __version__

    parser.add_argument("--version", action="version", version=f"filament-lab {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=ArgumentParser)
    sub.required = True
    found = {ep.name: ep for ep in entry_points(group=GROUP)}
    for name in sorted(found, key=lambda n: (ORDER.index(n) if n in ORDER else len(ORDER), n)):
        found[name].load()(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``filament-lab``; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except FilamentLabError as err:
        print(f"filament-lab {args.command}: error: {err}", file=sys.stderr)
        return 2
    except OSError as err:  # an output the system refuses: /proc, a read-only disk, a full one
        where = f"{err.filename}: " if err.filename else ""
        print(f"filament-lab {args.command}: error: {where}{err.strerror or err}",
              file=sys.stderr)
        return 2
    except KeyboardInterrupt as err:  # a command may say what it kept
        kept = f"; {err}" if str(err) else ""
        print(f"filament-lab {args.command}: interrupted{kept}", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
