"""Video frames in, contract frames out: the offline tracker behind ``filament-lab track``.

Per frame: tracers and filament by colour inside the arena (the wall masked out), tracers split
out of touching blobs, and the midline resampled to ``n_beads``. The midline's orientation is
kept frame to frame (whichever end is closer to the previous head). Which end is the head comes
from motion: the first frames are held until the centre of mass has moved one filament width,
and the end that leads is the head.
"""

from __future__ import annotations

import itertools
import sys
from collections.abc import Generator, Iterator
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
from filament_lab_bags.contract import Arena
from filament_lab_bags.errors import BagError
from filament_lab_bags.writer import BagWriter, refuse_existing

from .arena import ArenaNotFound, Calibration, find_arena
from .config import TrackConfig
from .midline import midline, polyline_length, resample
from .segment import TracerCounter, hsv_mask, to_hsv

HOLD_FRAMES = 200
#: Frames tried for measuring one tracer's footprint, and the mismatch that is reported.
FOOTPRINT_FRAMES, FOOTPRINT_TOLERANCE = 10, 0.15
#: Frames with a midline whose median width and length are checked against the configuration.
BODY_FRAMES = 10


@dataclass
class Tracked:
    """One frame's detections in the arena frame (metres), stamped in ns."""

    stamp_ns: int
    tracers_m: np.ndarray
    beads_m: np.ndarray


class FrameTracker:
    """Detections of one camera: calibrated on the first frame, then frame by frame.

    Args:
        config: What the camera sees.
        calibration: The arena's centre and scale (from :func:`find_arena`).
        shape: Image shape (rows, columns).
    """

    def __init__(self, config: TrackConfig, calibration: Calibration,
                 shape: tuple[int, int]) -> None:
        self.config = config
        self.calibration = calibration
        # Only the arena's bounding square is looked at.
        cx, cy = calibration.centre_px
        r = calibration.radius_px + 2
        self.x0, self.y0 = max(int(cx - r), 0), max(int(cy - r), 0)
        self.x1, self.y1 = min(int(cx + r) + 1, shape[1]), min(int(cy + r) + 1, shape[0])
        inside = calibration.inside_mask(shape, config.wall_margin)
        self.inside = np.ascontiguousarray(inside[self.y0 : self.y1, self.x0 : self.x1])
        self._offset = np.array([self.x0, self.y0], dtype=np.float64)
        d_px = config.tracer_diameter_m / calibration.metres_per_px
        self.tracer_px = d_px
        self.nominal_area_px = d_px**2 if config.tracer_shape == "square" else np.pi * d_px**2 / 4
        self.counter = TracerCounter(self.nominal_area_px, n_tracers=config.n_tracers)
        #: One line when the measured footprint differs from the configured one by > 15 %.
        self.footprint_note: str | None = None
        self._footprint_tries = 0
        width_px = config.bead_diameter_m / calibration.metres_per_px
        self.close_px = max(int(round(config.gap_close * width_px)), 1)
        self._previous: np.ndarray | None = None
        self._advance_px = 0.0
        self._chain: np.ndarray | None = None
        self.width_px = width_px
        #: One line when the filament seen is far from the configured bead_diameter_m or
        #: contour_length_m (the medians over the first BODY_FRAMES frames with a midline).
        self.body_note: str | None = None
        self._body_checked = False
        self._body_samples: list[tuple[float, float]] = []

    def detect(self, frame_bgr: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
        """Tracer centres and the oriented midline, both in pixels (midline None if unseen)."""
        cfg = self.config
        roi = frame_bgr[self.y0 : self.y1, self.x0 : self.x1]
        hsv = to_hsv(roi, blur_px=cfg.blur_px)
        tracer_mask = hsv_mask(hsv, cfg.tracer_hsv, inside=self.inside)
        chain = self._chain_mask(hsv)
        #: This frame's masks (filament, tracers) over the arena's bounding square.
        self.masks = (chain, tracer_mask)
        if self._footprint_tries < FOOTPRINT_FRAMES:
            self._measure_footprint(roi, tracer_mask, chain)
        tracers = self.counter.centres(roi, tracer_mask, chain, self.inside) + self._offset
        previous = None if self._previous is None else self._previous - self._offset
        advance_px = self._advance_px
        seen = None
        if previous is not None and self._chain is not None:
            # The pattern of bots and gaps along the body shows how far it slid (robots);
            # a uniform body (a worm) shows nothing, and the last speed is kept.
            seen = slide_along(self._chain, chain, previous, max_px=0.5 * self.width_px)
            if seen is not None:
                advance_px = seen
        self._chain = chain
        line, touching = midline(chain, cfg.n_beads, close_px=self.close_px, previous=previous,
                                 advance_px=advance_px)
        if line is not None:
            line = line + self._offset
            if not self._body_checked and not touching:
                self._sample_body(chain, line)
        if line is not None and self._previous is not None:
            same = np.abs(line - self._previous).sum()
            flipped = np.abs(line[::-1] - self._previous).sum()
            if flipped < same:
                line = line[::-1]
        if line is not None:
            if self._previous is not None:
                # The speed along the body, from the midlines (while the body touches itself,
                # from the measured slide when there is one).
                measured = (seen if touching and seen is not None
                            else along_contour(self._previous, line))
                self._advance_px = 0.5 * self._advance_px + 0.5 * measured
            self._previous = line
        return tracers, line

    def _sample_body(self, chain: np.ndarray, line: np.ndarray) -> None:
        """One frame's filament width (its mask's area over its midline's length) and length;
        the check runs once :data:`BODY_FRAMES` frames are in (or at :meth:`finish`)."""
        length_px = float(np.hypot(*np.diff(line, axis=0).T).sum())
        if length_px > 0:
            self._body_samples.append((float(np.count_nonzero(chain)) / length_px, length_px))
        if len(self._body_samples) >= BODY_FRAMES:
            self._check_body()

    def finish(self) -> None:
        """Run the checks still waiting for frames on the frames seen (a short video)."""
        if not self._body_checked and self._body_samples:
            self._check_body()

    def _check_body(self) -> None:
        """The filament's median width and length over the frames sampled, against the
        configuration: a factor of three off in width, or two in length, is said once (a
        bead_diameter_m or contour_length_m in the wrong unit gives wrong t*, W and ℓ_p/ℓ_c).
        One frame can mislead (a chain half hidden, one bot alone in view), so the medians
        decide. A robot chain's gaps make the width read low, hence the wide bands."""
        self._body_checked = True
        seen_width_px, length_px = (float(v) for v in np.median(self._body_samples, axis=0))
        m_per_px = self.calibration.metres_per_px
        notes = []
        frames = f"the median over {len(self._body_samples)} frames"
        if not 1 / 3 < seen_width_px / self.width_px < 3:
            notes.append(f"the filament is about {seen_width_px * m_per_px * 1e3:.3g} mm wide "
                         f"({seen_width_px:.1f} px, {frames}), not the configured "
                         f"bead_diameter_m {self.config.bead_diameter_m * 1e3:.3g} mm")
        configured = self.config.extra.get("contour_length_m")
        if configured and not 0.5 < length_px * m_per_px / configured < 2:
            notes.append(f"its midline is {length_px * m_per_px:.3g} m long ({frames}), not "
                         f"the configured contour_length_m {configured:g} m")
        if notes:
            self.body_note = "; ".join(notes) + " (check the configuration's units)"

    def _chain_mask(self, hsv: np.ndarray) -> np.ndarray:
        """The filament's mask over the arena's square, thresholded only near where the
        filament was (its last midline's box grown by half its length): a fraction of the
        pixels. When the filament reaches that window's edge, or there was none, the whole
        square is thresholded."""
        bounds, inside = self.config.chain_hsv, self.inside
        if self._previous is not None:
            body_px = float(np.hypot(*np.diff(self._previous, axis=0).T).sum())
            reach = 0.5 * body_px + 2 * self.width_px
            low = np.floor(self._previous.min(axis=0) - self._offset - reach).astype(int)
            high = np.ceil(self._previous.max(axis=0) - self._offset + reach).astype(int)
            x0, y0 = np.maximum(low, 0)
            x1, y1 = np.minimum(high, (hsv.shape[1], hsv.shape[0]))
            part = hsv_mask(hsv[y0:y1, x0:x1], bounds, inside=inside[y0:y1, x0:x1])
            at_edge = ((x0 > 0 and part[:, 0].any()) or (y0 > 0 and part[0].any())
                       or (x1 < hsv.shape[1] and part[:, -1].any())
                       or (y1 < hsv.shape[0] and part[-1].any()))
            if part.any() and not at_edge:
                mask = np.zeros(hsv.shape[:2], np.uint8)
                mask[y0:y1, x0:x1] = part
                return mask
        return hsv_mask(hsv, bounds, inside=inside)

    def full_masks(self, shape: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
        """The last frame's masks (filament, tracers) placed in a frame of ``shape``."""
        out = []
        for mask in self.masks:
            full = np.zeros(shape, np.uint8)
            full[self.y0 : self.y1, self.x0 : self.x1] = mask
            out.append(full)
        return out[0], out[1]

    @property
    def tracers_note(self) -> str | None:
        """One line when frames held a number of tracers far from the configured n_tracers."""
        return self.counter.note

    @property
    def tracer_area_px(self) -> float:
        """One tracer's footprint (px²): measured from the footage once it has been."""
        return self.counter.tracer_area_px

    def _measure_footprint(self, roi: np.ndarray, tracer_mask: np.ndarray,
                           chain: np.ndarray) -> None:
        """One tracer's footprint from the first frame with enough isolated tracers (up to
        ``FOOTPRINT_FRAMES`` are tried; the configured size and shape are kept otherwise)."""
        self._footprint_tries += 1
        if not self.counter.measure(roi, tracer_mask, chain, self.inside):
            return
        self._footprint_tries = FOOTPRINT_FRAMES
        area = self.counter.tracer_area_px
        ratio = area / self.nominal_area_px
        if abs(ratio - 1) > FOOTPRINT_TOLERANCE:
            hint = (" (check tracer_diameter_m and arena_diameter_m)" if not 0.5 < ratio < 2
                    else f" (tracer_shape is {self.config.tracer_shape})")
            self.footprint_note = (
                f"a single tracer covers {area:.0f} px², {ratio:.2f}× the "
                f"{self.nominal_area_px:.0f} px² of the configured "
                f"{self.config.tracer_diameter_m * 1e3:.3g} mm {self.config.tracer_shape}"
                f"{hint}; counting with the measured footprint")


def slide_along(before: np.ndarray, after: np.ndarray, line: np.ndarray, *,
                max_px: float) -> float | None:
    """How far the body slid along ``line`` between two masks (px, towards its first point),
    from the cross-correlation of the masks sampled along it; None without a clear pattern.

    Only shifts up to ``max_px`` are considered (half a bot: the pattern of bots repeats).
    """
    guide = resample(line, max(int(polyline_length(line)), 8))
    xs = np.clip(np.round(guide[:, 0]).astype(int), 0, before.shape[1] - 1)
    ys = np.clip(np.round(guide[:, 1]).astype(int), 0, before.shape[0] - 1)
    f = before[ys, xs].astype(np.float64)
    g = after[ys, xs].astype(np.float64)
    for profile in (f, g):  # a pattern: at least a few samples on and off the mask
        on = int((profile > 0).sum())
        if min(on, len(profile) - on) < 3:
            return None
    f, g = f - f.mean(), g - g.mean()
    n = len(f)
    reach = int(min(max_px, n // 4))
    lags = np.arange(-reach, reach + 1)
    # corr[t] = Σ_s g[s]·f[s + t], normalised; index n − 1 of the full correlation is t = 0.
    corr = np.correlate(f, g, "full")[n - 1 - reach : n + reach] / (
        np.sqrt((f * f).sum() * (g * g).sum()) or 1.0)
    best = int(np.argmax(corr))
    if corr[best] < 0.5 or best in (0, len(lags) - 1):
        return None
    a, b, c = corr[best - 1 : best + 2]
    peak = lags[best] + (0.5 * (a - c) / (a - 2 * b + c) if a - 2 * b + c < 0 else 0.0)
    step = polyline_length(line) / (len(guide) - 1)
    return float(peak * step)


def along_contour(before: np.ndarray, after: np.ndarray) -> float:
    """Mean displacement of interior points along the midline's tangent, towards its first
    point (px): how far the body slid along itself between two frames."""
    if len(before) < 3:
        return 0.0
    tangent = before[:-2] - before[2:]
    norm = np.hypot(*tangent.T)
    ok = norm > 0
    if not ok.any():
        return 0.0
    moved = ((after[1:-1] - before[1:-1]) * tangent).sum(axis=1)
    return float(np.mean(moved[ok] / norm[ok]))


def frames_of(video: Path) -> tuple[cv2.VideoCapture, float, int]:
    """Open a video; returns the capture, its frame rate and frame count (0 if unknown)."""
    capture = cv2.VideoCapture(str(video))
    if not capture.isOpened():
        raise BagError(f"{video}: cannot open the video")
    return capture, float(capture.get(cv2.CAP_PROP_FPS) or 0.0), int(
        capture.get(cv2.CAP_PROP_FRAME_COUNT) or 0)


class HeadFirst:
    """Which end is the head: the one that leads once the centre of mass has moved one width.

    :class:`HeadHold` holds frames until :meth:`update` decides.
    """

    def __init__(self, width_m: float) -> None:
        self.width_m = width_m
        self.start: np.ndarray | None = None
        self.flip: bool | None = None

    def update(self, beads_m: np.ndarray) -> bool | None:
        """Feed one midline (m); returns whether to reverse it, None while undecided."""
        if self.flip is None:
            com = beads_m.mean(axis=0)
            self.start = com if self.start is None else self.start
            motion = com - self.start
            if np.hypot(*motion) >= self.width_m:
                self.flip = bool(np.dot(beads_m[0] - beads_m[-1], motion) < 0)
        return self.flip


#: What an annotated video and a preview image may be written as.
ANNOTATE_SUFFIXES = (".mp4", ".avi", ".mkv", ".mov")
PREVIEW_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff")


def check_track_outputs(video: Path, config: TrackConfig, out: Path | None, *,
                        annotate: Path | None = None, preview: Path | None = None,
                        force: bool = False, keep: tuple[Path, ...] = ()) -> None:
    """Every output of a ``track`` command checked before any is written (a refused one
    leaves nothing behind): the bag, the annotated video and the preview image.

    Raises:
        FilamentLabError: An output exists without ``force``, is (or holds) an input, has the
            wrong suffix, or two outputs are one file.
    """
    from filament_lab_bags.errors import FilamentLabError

    from .preview import check_output

    named = [p for p in (out, annotate, preview) if p is not None]
    if len({p.resolve() for p in named}) < len(named):
        raise FilamentLabError("--out, --annotate and --preview must name different files")
    if out is not None:
        refuse_existing(out, force=force, kind="bag", keep=(
            video, *keep, *((Path(config.calibration),) if config.calibration else ())))
    inputs = (*keep, *((Path(config.calibration),) if config.calibration else ()))
    if annotate is not None:
        check_output(annotate, video, ANNOTATE_SUFFIXES, force=force, keep=inputs)
    if preview is not None:
        check_output(preview, video, PREVIEW_SUFFIXES, force=force, keep=inputs)


def track(video: Path, config: TrackConfig, out: Path, *, force: bool = False,
          progress: bool = True, annotate: Path | None = None,
          keep: tuple[Path, ...] = ()) -> dict:
    """Track ``video`` into a contract bag at ``out``; returns a short report. With
    ``annotate``, every frame is also written there with the overlay of :mod:`.preview`.
    ``keep``: other inputs (the configuration file) that ``force`` must not delete, besides
    the video and the calibration.

    Raises:
        BagError: The video cannot be read.
        ArenaNotFound: No arena circle (the detection image is written beside ``out``).
        OutputExistsError: ``out`` exists and ``force`` is false, or is (or holds) an input.
    """
    from tqdm import tqdm

    check_track_outputs(video, config, out, annotate=annotate, force=force, keep=keep)
    capture, fps, count = frames_of(video)
    fps = fps or config.fps
    if not fps > 0:
        capture.release()
        raise BagError(f"{video}: the video has no frame rate; set fps in the configuration")
    frames = undistorted_frames(capture, config)
    first = next(frames, None)
    if first is None:
        raise BagError(f"{video}: no frame could be decoded")
    try:
        calibration = find_arena(first, config.arena_diameter_m)
    except ArenaNotFound as err:
        capture.release()
        image = out.with_name(out.name + ".arena-detection.png")
        if image.exists() and not force:  # a file of the user's, or an earlier attempt's
            raise ArenaNotFound(f"{err}; the frame was not written: {image} exists "
                                "(--force replaces it)") from None
        image.parent.mkdir(parents=True, exist_ok=True)
        cv2.imwrite(str(image), first)
        raise ArenaNotFound(f"{err}; the frame is in {image}") from None
    tracker = FrameTracker(config, calibration, first.shape[:2])
    annotator = None
    if annotate is not None:
        from .preview import Annotator, overlay

        annotator = Annotator(annotate, fps, first.shape[:2])
    bar = tqdm(total=count or None, unit="frame", disable=not progress, file=sys.stderr,
               desc="track", delay=2.0)
    hold = HeadHold(config, calibration, source=str(video), fps=fps)
    writer: BagWriter | None = None
    seen = written = stale = 0
    counts: list[int] = []

    def emit(ready: list[Tracked]) -> None:
        nonlocal writer, written
        for t in ready:
            if writer is None:
                assert hold.arena is not None  # released frames come after their /arena
                writer = BagWriter(out, arena=hold.arena, force=force).__enter__()
            writer.write_frame(t.stamp_ns, tracers_m=t.tracers_m, beads_m=t.beads_m)
            written += 1

    try:
        for index, frame in enumerate(itertools.chain([first], frames)):
            seen += 1
            bar.update(1)
            tracers_px, line_px = tracker.detect(frame)
            counts.append(len(tracers_px))
            if annotator is not None:
                shown = line_px[::-1] if line_px is not None and hold.head.flip else line_px
                annotator.write(overlay(frame, calibration, tracers_px, shown,
                                        tracer_px=tracker.tracer_px))
            if line_px is None:
                stale += 1
                continue
            emit(hold.push(Tracked(round(index / fps * 1e9), calibration.to_metres(tracers_px),
                                   calibration.to_metres(line_px))))
        emit(hold.release())  # the filament never moved one width: the order as seen
        tracker.finish()
    finally:
        bar.close()
        capture.release()
        if annotator is not None:
            annotator.close()
        if writer is not None:
            writer.__exit__(None, None, None)
    if writer is None:
        raise BagError(f"{video}: the filament was not found in any frame (check chain_hsv)")
    skipped = tracker.counter.largest_skipped
    return {"frames": seen, "written": written, "without_filament": stale,
            "metres_per_px": calibration.metres_per_px,
            "tracer_area_px": tracker.tracer_area_px, "footprint_note": tracker.footprint_note,
            "body_note": tracker.body_note, "tracers_note": tracker.tracers_note,
            "tracers_per_frame": [int(np.min(counts)), float(np.median(counts)),
                                  int(np.max(counts))],
            "n_tracers": config.n_tracers,
            "skipped_note": (f"blobs of up to {skipped:.0f} tracers' area were skipped as not "
                             "tracers (does tracer_hsv catch the floor or the wall?)"
                             if skipped else None)}


def _undistorter(config: TrackConfig, shape: tuple[int, int]):  # noqa: ANN202
    if not config.calibration:
        return lambda frame: frame
    from .calibrate import CalibrationError, Undistorter, load_calibration

    try:
        return Undistorter(load_calibration(Path(config.calibration)), shape)
    except CalibrationError as err:
        if str(err).startswith(config.calibration):
            raise
        raise CalibrationError(f"{config.calibration}: {err}") from None


def arena_of(config: TrackConfig, calibration: Calibration, held: list[Tracked], *,
             source: str, fps: float) -> Arena:
    """The /arena of a tracked camera, the same live (tracker_node) and offline (``track``).

    ``n_tracers`` and ``contour_length_m`` are medians over ``held``, the frames seen before the
    head was known (a configured ``n_tracers`` or ``contour_length_m`` wins); ``source`` is the
    video file, camera index or stream URL.
    """
    lengths = [polyline_length(t.beads_m) for t in held]
    n_tracers = config.n_tracers or int(np.median([len(t.tracers_m) for t in held]))
    return Arena(
        system=config.system, arena_diameter_m=config.arena_diameter_m,
        tracer_diameter_m=config.tracer_diameter_m, n_tracers=n_tracers,
        bead_diameter_m=config.bead_diameter_m, n_beads=config.n_beads,
        contour_length_m=float(config.extra.get("contour_length_m", np.median(lengths))),
        extra={**config.extra, "source": source, "fps": fps,
               "camera": {"calibration": config.calibration or None,
                          "centre_px": list(calibration.centre_px),
                          "radius_px": calibration.radius_px,
                          "metres_per_px": calibration.metres_per_px}},
    )


class HeadHold:
    """Frames held until the head is known, then released head first, after /arena.

    The offline tracker and the live node both feed every tracked frame to :meth:`push`; the
    first frames are held until the centre of mass has moved one width (or ``HOLD_FRAMES``
    frames have passed), :attr:`arena` is then built from them by :func:`arena_of`, and from
    there on every frame comes back at once, in the head-first order.
    """

    def __init__(self, config: TrackConfig, calibration: Calibration, *, source: str,
                 fps: float) -> None:
        self.config, self.calibration = config, calibration
        self.source, self.fps = source, fps
        self.head = HeadFirst(config.bead_diameter_m)
        self.held: list[Tracked] = []
        self.arena: Arena | None = None

    def push(self, tracked: Tracked) -> list[Tracked]:
        """Feed one frame; returns the frames ready to publish (none while held)."""
        if self.arena is not None:
            return [self._oriented(tracked)]
        self.held.append(tracked)
        if self.head.update(tracked.beads_m) is None and len(self.held) < HOLD_FRAMES:
            return []
        return self.release()

    def release(self) -> list[Tracked]:
        """Every held frame (at the end of a video, even with the head still unknown)."""
        if not self.held:
            return []
        if self.head.flip is None:
            self.head.flip = False
        self.arena = arena_of(self.config, self.calibration, self.held, source=self.source,
                              fps=self.fps)
        held, self.held = self.held, []
        return [self._oriented(t) for t in held]

    def _oriented(self, t: Tracked) -> Tracked:
        return Tracked(t.stamp_ns, t.tracers_m, t.beads_m[::-1]) if self.head.flip else t


def undistorted_frames(capture: cv2.VideoCapture, config: TrackConfig) -> Iterator[np.ndarray]:
    """Every frame of an open capture, undistorted when the configuration names a calibration."""
    undistort = None
    ok, frame = capture.read()
    while ok:
        if undistort is None:
            undistort = _undistorter(config, frame.shape[:2])
        yield undistort(frame)
        ok, frame = capture.read()


def _tracked_frames(video: Path, config: TrackConfig
                    ) -> Generator[tuple[FrameTracker, np.ndarray], None, None]:
    """Each (undistorted) frame of ``video`` with the tracker calibrated on the first, for
    tests and tools; the caller calls ``detect``."""
    capture, _, _ = frames_of(video)
    try:
        frames = undistorted_frames(capture, config)
        first = next(frames, None)
        if first is None:
            raise BagError(f"{video}: no frame could be decoded")
        tracker = FrameTracker(config, find_arena(first, config.arena_diameter_m),
                               first.shape[:2])
        for frame in itertools.chain([first], frames):
            yield tracker, frame
    finally:
        capture.release()


def iter_tracked(video: Path,
                 config: TrackConfig) -> Iterator[tuple[np.ndarray, np.ndarray | None]]:
    """Raw detections (tracers px, midline px or None) of every frame, for tests and tools."""
    for tracker, frame in _tracked_frames(video, config):
        yield tracker.detect(frame)


def preview(video: Path, config: TrackConfig, out: Path, *, frame_index: int = 0,
            force: bool = False) -> dict:
    """Write the overlay of :mod:`.preview` (masks included) for one frame as a PNG; frames
    before it are tracked too, so the footprint and the midline's orientation are as the
    tracker has them there (the head is the end that led the motion so far; on the first
    frames, before the filament has moved one width, it is not known yet). Returns the
    frame's tracer count and whether a midline was seen."""
    from .preview import check_output, overlay

    check_output(out, video, PREVIEW_SUFFIXES, force=force)
    head = HeadFirst(config.bead_diameter_m)
    shown = None
    frames = _tracked_frames(video, config)
    for index, (tracker, frame) in enumerate(frames):
        tracers_px, line_px = tracker.detect(frame)
        calibration = tracker.calibration
        if line_px is not None and head.update(calibration.to_metres(line_px)):
            line_px = line_px[::-1]
        if index == frame_index:
            shown = overlay(frame, calibration, tracers_px, line_px,
                            tracer_px=tracker.tracer_px,
                            masks=tracker.full_masks(frame.shape[:2]))
            break
    frames.close()
    if shown is None:
        raise BagError(f"{video}: has no frame {frame_index}")
    tracker.finish()
    out.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(out), shown):
        raise BagError(f"{out}: cannot write the preview here")
    return {"tracers": len(tracers_px), "midline": line_px is not None,
            "footprint_note": tracker.footprint_note, "body_note": tracker.body_note}
