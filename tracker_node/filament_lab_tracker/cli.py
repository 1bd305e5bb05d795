"""``filament-lab track VIDEO --config YAML --out BAG``: offline tracking of a video file."""

from __future__ import annotations

import argparse
import sys

from filament_lab_bags.values import parse_whole, path_arg, real_arg, whole_arg


def register_track(subparsers: argparse._SubParsersAction) -> None:
    """Add ``track``."""
    parser = subparsers.add_parser(
        "track", help="track a video file into a contract bag (metres, seconds)",
        description=(
            "Track the filament and the tracers of a top-view video into /chain, /tracers and "
            "/arena. The arena circle is found in the first frame and sets the centre and the "
            "metres per pixel from arena_diameter_m; nothing about the camera is typed in. "
            "Required configuration keys: system, arena_diameter_m, tracer_diameter_m, "
            "bead_diameter_m (m), n_beads, chain_hsv and tracer_hsv (OpenCV HSV bounds, "
            "e.g. [[90, 80, 40], [130, 255, 255]]). Optional: tracer_shape (disc or square), "
            "wall_margin (fraction of the radius, default 0.005), gap_close (fraction of the "
            "filament width, default 0.6), fps, contour_length_m, n_tracers (how many tracers "
            "are in the arena: each frame's counts are rounded to it where the blobs allow)."
        ),
    )
    parser.add_argument("video", type=path_arg,
                        help="video file (any container and codec OpenCV's FFmpeg decodes; not an "
                             "image sequence: join one with ffmpeg -i frame_%%03d.png out.mp4)")
    parser.add_argument("--config", type=path_arg, required=True, help="tracking YAML")
    parser.add_argument("--out", type=path_arg, help="bag directory to write (not needed with "
                        "--preview or --suggest-hsv alone)")
    parser.add_argument("--preview", type=path_arg, metavar="OUT.png",
                        help="write one frame with the masks (filament magenta, tracers green), "
                        "the arena circle, tracers numbered by cluster and the midline with its "
                        "head, then stop (unless --out is given)")
    parser.add_argument("--frame", type=whole_arg, default=0,
                        help="with --preview: the frame it shows (0 = the first)")
    parser.add_argument("--suggest-hsv", action="store_true",
                        help="propose chain_hsv and tracer_hsv from the first frame by colour "
                        "clustering inside the arena, printed as YAML (the configuration needs "
                        "only arena_diameter_m for this)")
    parser.add_argument("--write-config", type=path_arg, metavar="OUT.yaml",
                        help="with --suggest-hsv: write a complete configuration that --preview "
                        "and track take as it is: the given keys, the suggested bounds, and what "
                        "is missing of system, tracer_diameter_m, bead_diameter_m (m) and "
                        "n_beads measured on the first frame (check them)")
    parser.add_argument("--annotate", type=path_arg, metavar="OUT.mp4",
                        help="also write every tracked frame with the overlay of --preview")
    parser.add_argument("--force", action="store_true",
                        help="replace an existing --out, --preview or --annotate")
    parser.add_argument("--quiet", action="store_true", help="no progress bar or summary")
    parser.set_defaults(func=_track)


def _track(args: argparse.Namespace) -> int:
    from filament_lab_bags.errors import BagError, FilamentLabError, not_a_file

    from .config import load_config
    from .video import check_track_outputs, preview, track

    if not args.video.is_file():
        hint = ("; an image sequence is not read: join it into a video first (ffmpeg -i "
                f"{args.video.name} out.mp4)") if "%" in args.video.name else ""
        raise BagError(not_a_file(args.video, "video file") + hint)
    if args.write_config is not None and not args.suggest_hsv:
        raise FilamentLabError("--write-config goes with --suggest-hsv")
    if args.suggest_hsv:
        _suggest(args)
        if args.out is None and args.preview is None:
            return 0
    if args.out is None and args.preview is None:
        raise FilamentLabError("track needs --out BAG (or --preview PNG, or --suggest-hsv)")
    if args.frame < 0:
        raise FilamentLabError("--frame counts from 0")
    if args.frame and args.preview is None:
        raise FilamentLabError("--frame goes with --preview")
    config = load_config(args.config)
    for note in config.notes:
        print(f"filament-lab track: note: {note}", file=sys.stderr)
    check_track_outputs(args.video, config, args.out, annotate=args.annotate,
                        preview=args.preview, force=args.force, keep=(args.config,))
    if args.preview is not None:
        shown = preview(args.video, config, args.preview, frame_index=args.frame,
                        force=args.force)
        if not args.quiet:
            print(f"frame {args.frame}: {shown['tracers']} tracers, "
                  f"{'a' if shown['midline'] else 'no'} midline -> {args.preview}")
        if args.out is None:
            return 0
    report = track(args.video, config, args.out, force=args.force, progress=not args.quiet,
                   annotate=args.annotate, keep=(args.config,))
    for note in (report["footprint_note"], report["body_note"], report["tracers_note"],
                 report["skipped_note"]):
        if note:
            print(f"filament-lab track: warning: {note}", file=sys.stderr)
    low, median, high = report["tracers_per_frame"]
    if high == 0:
        print("filament-lab track: warning: no tracer was found in any frame (check "
              "tracer_hsv; a run without tracers is still tracked)", file=sys.stderr)
    if not args.quiet:
        against = (f" against n_tracers {report['n_tracers']} (error {low - report['n_tracers']:+d}"
                   f" … {high - report['n_tracers']:+d})" if report["n_tracers"] else "")
        print(f"{report['written']} of {report['frames']} frames tracked "
              f"({report['metres_per_px'] * 1e3:.3f} mm/px); tracers per frame {low}, "
              f"{median:g}, {high} (min, median, max){against} -> {args.out}")
    return 0


def _suggest(args: argparse.Namespace) -> None:
    """``--suggest-hsv``: bounds from the first frame, printed as YAML."""
    import yaml
    from filament_lab_bags.errors import BagError
    from filament_lab_bags.yamlfile import load_yaml

    from .arena import find_arena
    from .config import TrackConfigError, _number
    from .preview import suggest_hsv
    from .video import frames_of

    data = load_yaml(args.config, error=TrackConfigError, what="configuration file")
    if not isinstance(data, dict) or "arena_diameter_m" not in data:
        raise TrackConfigError(f"{args.config}: --suggest-hsv needs arena_diameter_m")
    _number(data["arena_diameter_m"], "arena_diameter_m", str(args.config), low=0.0,
            low_open=True)
    capture, _, _ = frames_of(args.video)
    ok, frame = capture.read()
    capture.release()
    if not ok:
        raise BagError(f"{args.video}: no frame could be decoded")
    try:
        bounds = suggest_hsv(frame, find_arena(frame, float(data["arena_diameter_m"])))
    except ValueError as err:
        raise BagError(f"{args.video}: {err}") from None
    print("# suggested from the first frame by colour clustering; check with --preview")
    print(yaml.safe_dump(bounds, default_flow_style=None, sort_keys=False).strip())
    if args.write_config is None:
        return
    from filament_lab_bags.writer import refuse_existing

    from .config import TrackConfig
    from .preview import measure_sizes

    refuse_existing(args.write_config, force=args.force, keep=(args.video, args.config),
                    kind="file")
    try:
        measured = measure_sizes(frame, find_arena(frame, float(data["arena_diameter_m"])),
                                 bounds, square=data.get("tracer_shape") == "square")
    except ValueError as err:
        raise BagError(f"{args.video}: {err}") from None
    guessed = [k for k in measured if k not in data]
    config = {**{k: measured[k] for k in guessed}, **data, **bounds}
    TrackConfig.from_dict(config, source=str(args.write_config))  # what track will read
    note = (f"# {', '.join(guessed)} measured on the first frame of {args.video.name}: check "
            "them\n" if guessed else "")
    args.write_config.write_text(
        f"# written by filament-lab track --suggest-hsv from {args.config.name}\n{note}"
        + yaml.safe_dump(config, default_flow_style=None, sort_keys=False))
    print(f"complete configuration -> {args.write_config}")


def register_calibrate(subparsers: argparse._SubParsersAction) -> None:
    """Add ``calibrate``: camera matrix and distortion from checkerboard views."""
    parser = subparsers.add_parser(
        "calibrate", help="camera calibration from checkerboard images or a video",
        description=(
            "Find a checkerboard's inner corners in images or video frames and solve for the "
            "camera matrix and distortion (OpenCV). Writes YAML with camera_matrix, "
            "dist_coeffs, image_width, image_height, rms_px (and floor_homography with "
            "--floor); name it under 'calibration' in a track configuration to undistort (and "
            "rectify) frames before tracking."
        ),
    )
    parser.add_argument("views", type=path_arg, nargs="+", help="images and/or videos of the board")
    parser.add_argument("--pattern", required=True,
                        help="inner corners as COLUMNSxROWS, e.g. 9x6")
    parser.add_argument("--square-m", type=real_arg, required=True, help="square side in metres")
    parser.add_argument("--every", type=whole_arg, default=10, help="use every Nth video frame")
    parser.add_argument("--floor", type=path_arg, default=None,
                        help="one image of the same board lying flat on the arena floor: adds "
                        "floor_homography, so that a tilted camera's frames are rectified into "
                        "a top view before tracking")
    parser.add_argument("--out", type=path_arg, required=True, help="calibration YAML to write")
    parser.add_argument("--force", action="store_true", help="replace an existing --out")
    parser.set_defaults(func=_calibrate)


def _calibrate(args: argparse.Namespace) -> int:
    import yaml
    from filament_lab_bags.errors import FilamentLabError
    from filament_lab_bags.writer import prepare_output, refuse_existing

    from .calibrate import calibrate

    try:
        columns, rows = (parse_whole(v) for v in args.pattern.lower().split("x"))
    except ValueError:
        raise FilamentLabError(f"--pattern takes COLUMNSxROWS, got {args.pattern!r}") from None
    # OpenCV's chessboard finder needs at least 3 inner corners a side; a printed board has
    # tens, and a thousand a side would be a mistyped number.
    if not (3 <= columns <= 1000 and 3 <= rows <= 1000):
        raise FilamentLabError(f"--pattern counts inner corners, from 3x3 to 1000x1000, got "
                               f"{args.pattern!r}")
    # A board's square is millimetres to decimetres; OpenCV's solver fails far outside that.
    if not 1e-5 <= args.square_m <= 10:
        raise FilamentLabError(f"--square-m must be a positive length in metres, from 1e-5 to "
                               f"10, got {args.square_m:g}")
    if args.every < 1:
        raise FilamentLabError(f"--every must be at least 1, got {args.every}")
    refuse_existing(args.out, force=args.force, kind="file", marker="camera_matrix",
                    keep=(*args.views, *((args.floor,) if args.floor else ())))  # nor a view
    result = calibrate(args.views, pattern=(columns, rows), square_m=args.square_m,
                       every=args.every, floor=args.floor)
    prepare_output(args.out, force=args.force, kind="file", marker="camera_matrix")
    args.out.write_text(yaml.safe_dump(result, sort_keys=False))
    if result["rms_px"] > 1.0:  # corners found to a tenth of a pixel give a few tenths here
        print(f"filament-lab calibrate: warning: the reprojection error {result['rms_px']:.2f} "
              "px is large for a checkerboard (well under 1 px when the views are sharp and "
              "cover the frame); check the views before tracking with it", file=sys.stderr)
    floor = (f"; floor homography {result['floor_rms_px']:.3f} px"
             if "floor_rms_px" in result else "")
    print(f"{result['views']} views, reprojection error {result['rms_px']:.3f} px{floor} "
          f"-> {args.out}")
    return 0
