"""``filament-lab reprocess`` and ``compare``, registered through the filament_lab.commands
group."""

from __future__ import annotations

import argparse

from filament_lab_bags.values import path_arg, real_arg

from .defaults import DEFAULT_LINK_FACTOR, MAX_LINK_FACTOR


def register_reprocess(subparsers: argparse._SubParsersAction) -> None:
    """Add ``reprocess BAG --out DIR``."""
    parser = subparsers.add_parser(
        "reprocess",
        help="all metrics of a bag: timeseries.csv, summary.json and the report",
        description=(
            "Reprocess a rosbag2 MCAP directory or .mcap file that follows the topic contract "
            "(/chain, /tracers, /arena). Writes DIR/timeseries.csv (t in s since the first "
            "frame, counts, ⟨s⟩, ⟨r⟩ in m), DIR/summary.json (s_L, k_eff in 1/s, t_star in s, "
            "lp_m, lc_m, lp_over_lc, W_m, W_over_D, s_norm_L …; null where the bag cannot tell) "
            "and one PNG per paper panel with report.html. A truncated bag is read as far as "
            "it goes, with a warning."
        ),
    )
    parser.add_argument("bag", type=path_arg, help="bag directory or .mcap file")
    parser.add_argument("--out", type=path_arg, required=True, help="output directory")
    parser.add_argument("--force", action="store_true", help="replace an existing --out")
    parser.add_argument("--link-factor", type=real_arg, default=DEFAULT_LINK_FACTOR,
                        help="tracers closer than this many tracer diameters are linked "
                             "(default %(default)s)")
    parser.add_argument("--master-curve", type=path_arg, metavar="JSON",
                        help="master curve ⟨s⟩_L(W/D) for the forecast of s_L = ⟨s⟩_L − 1 (the "
                             "master_curve.json of `filament-lab figures`; `none`: the ⟨s⟩(t) "
                             "fit alone; default: the one packaged from the committed sweep, "
                             "the simulator at D = 50 σ, N_t = 600)")
    parser.add_argument("--W-window", default="contour", metavar="WINDOW",
                        help="what closes a sweep-width window W: contour (the centre of mass "
                             "has travelled ℓ_c: the paper's Methods, the default), crossing (it "
                             "has travelled D: the crossing time), or a time in s (an interval "
                             "t*, SI Fig. S10)")
    parser.add_argument("--no-report", action="store_true", help="skip the figures")
    parser.add_argument("--quiet", action="store_true", help="no progress bar or summary line")
    parser.set_defaults(func=_reprocess)


def _reprocess(args: argparse.Namespace) -> int:
    from filament_lab_bags.errors import FilamentLabError

    from .forecast import MasterCurve
    from .reprocess import reprocess

    if not 0 < args.link_factor <= MAX_LINK_FACTOR:
        raise FilamentLabError(f"--link-factor must be a positive number at most "
                               f"{MAX_LINK_FACTOR:g} (tracer diameters), got {args.link_factor:g}")
    window = _W_window(args.W_window)
    curve: MasterCurve | bool | None = True
    if str(args.master_curve) == "none":
        curve = None
    elif args.master_curve is not None:
        try:
            curve = MasterCurve.load(args.master_curve)
        except ValueError as exc:
            raise FilamentLabError(f"--master-curve {exc}") from None
    summary = reprocess(args.bag, args.out, force=args.force, link_factor=args.link_factor,
                        progress=not args.quiet, report=not args.no_report, master_curve=curve,
                        W_window=window)
    if not args.quiet:
        print(f"{summary['n_frames']} frames, ⟨s⟩_L − 1 = s_L = {_f(summary['s_L'])}, "
              f"t* = {_f(summary['t_star'])} s, ℓ_p/ℓ_c = {_f(summary['lp_over_lc'])}, "
              f"W = {_f(summary['W_m'])} m -> {args.out}")
        forecast = summary["forecast"]
        if not summary["saturated"] and forecast["s_L"] is not None:
            high = "open" if forecast["high"] is None else f"{forecast['high']:.3g}"
            print(f"forecast of the end state: s_L = ⟨s⟩_L − 1 = {forecast['s_L']:.3g} (95 %: "
                  f"{forecast['low']:.3g}…{high}, from the {forecast['source']})")
    return 0


def _f(value: float | None) -> str:
    return "null" if value is None else f"{value:.4g}"


def _W_window(text: str) -> str | float:
    """``--W-window``: contour, crossing or a positive time in seconds."""
    from filament_lab_bags.errors import FilamentLabError
    from filament_lab_bags.values import parse_real

    if text in ("contour", "crossing"):
        return text
    try:
        seconds = parse_real(text)
    except ValueError:
        seconds = None
    if seconds is None or not seconds > 0:
        raise FilamentLabError(f"--W-window must be contour, crossing or a time in s greater "
                               f"than 0, got {text!r}")
    return seconds
