"""The first minutes at a new arena: a preview of one frame, HSV bounds suggested, and an
annotated video to check a whole run by eye.

``track --preview OUT.png`` draws, on one frame, the two colour masks, the arena circle the
scale comes from, the tracers numbered by cluster and the midline with its head.
``--suggest-hsv`` clusters the colours inside the arena (OpenCV k-means on HSV, hue on its
circle) and prints bounds for the filament and the tracers as YAML (:func:`suggest_hsv`).
``--annotate OUT.mp4`` writes every frame with the same overlay.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import cv2
import numpy as np

from .arena import Calibration

#: BGR colours of the overlay.
ARENA_BGR, MIDLINE_BGR, HEAD_BGR, TEXT_BGR = (0, 200, 255), (255, 0, 255), (0, 0, 255), (0, 0, 0)
PALETTE = [(31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40), (148, 103, 189),
           (140, 86, 75), (227, 119, 194), (127, 127, 127), (188, 189, 34), (23, 190, 207)]


def _cluster_labels(points: np.ndarray, link: float) -> np.ndarray:
    """Connected components of points closer than ``link`` (the design's rule, for drawing
    only: the analysis package owns the clusters of record)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    n = len(points)
    pairs = cKDTree(points).query_pairs(link, output_type="ndarray")
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    return connected_components(graph, directed=False)[1]


def overlay(frame_bgr: np.ndarray, calibration: Calibration, tracers_px: np.ndarray,
            midline_px: np.ndarray | None, *, tracer_px: float, numbers: bool = True,
            masks: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
    """The frame with the arena circle, tracers coloured (and numbered) by cluster, and the
    midline with its head (the first point) as a filled dot; ``masks`` (chain, tracers), full
    frame size, are tinted in magenta and green."""
    image = frame_bgr.copy()
    if masks is not None:
        chain, tracers = masks
        tint = image.astype(np.float32)
        tint[chain > 0] = 0.5 * tint[chain > 0] + 0.5 * np.array((255, 0, 255), np.float32)
        tint[tracers > 0] = 0.5 * tint[tracers > 0] + 0.5 * np.array((0, 255, 0), np.float32)
        image = tint.astype(np.uint8)
    cx, cy = calibration.centre_px
    cv2.circle(image, (int(round(cx)), int(round(cy))), int(round(calibration.radius_px)),
               ARENA_BGR, 2, cv2.LINE_AA)
    cv2.drawMarker(image, (int(round(cx)), int(round(cy))), ARENA_BGR, cv2.MARKER_CROSS, 20, 2)
    if len(tracers_px):
        labels = _cluster_labels(tracers_px, 1.2 * tracer_px)
        radius = max(int(round(tracer_px / 2)), 2)
        for (x, y), label in zip(tracers_px, labels):
            colour = PALETTE[int(label) % len(PALETTE)]
            cv2.circle(image, (int(round(x)), int(round(y))), radius, colour, 2, cv2.LINE_AA)
        if numbers:
            for label in np.unique(labels):
                x, y = tracers_px[labels == label].mean(axis=0)
                cv2.putText(image, str(int(label)), (int(x) + radius, int(y) - radius),
                            cv2.FONT_HERSHEY_SIMPLEX, 0.4, TEXT_BGR, 1, cv2.LINE_AA)
    if midline_px is not None:
        points = np.round(midline_px).astype(np.int32).reshape(-1, 1, 2)
        cv2.polylines(image, [points], False, MIDLINE_BGR, 2, cv2.LINE_AA)
        hx, hy = points[0, 0]
        cv2.circle(image, (int(hx), int(hy)), 6, HEAD_BGR, -1, cv2.LINE_AA)
        cv2.putText(image, "head", (int(hx) + 8, int(hy) - 8), cv2.FONT_HERSHEY_SIMPLEX, 0.5,
                    HEAD_BGR, 1, cv2.LINE_AA)
    return image


def _hsv_points(hsv: np.ndarray) -> np.ndarray:
    """HSV pixels as points where hue is on its circle: (s cos h, s sin h, v), float32."""
    h = hsv[:, 0].astype(np.float32) * (np.pi / 90.0)
    s = hsv[:, 1].astype(np.float32)
    return np.column_stack([s * np.cos(h), s * np.sin(h), hsv[:, 2].astype(np.float32)])


def _bounds(hsv: np.ndarray) -> list[list[int]]:
    """Bounds around a colour cluster: the 2nd–98th percentiles widened by 10 % of their range
    (and 8 levels), hue taken around the cluster's circular mean (no wrap across 0/179); all
    hues for a grey or dark colour, whose hue is noise."""
    h = hsv[:, 0].astype(np.float64)
    mean = np.angle(np.mean(np.exp(1j * h * np.pi / 90.0))) * 90.0 / np.pi % 180
    dh = (h - mean + 90) % 180 - 90
    lo_h, hi_h = np.percentile(dh, [2, 98])
    if np.median(hsv[:, 1]) < 50 or hi_h - lo_h > 60:  # greys and darks: hue is noise
        mean, lo_h, hi_h = 90.0, -200.0, 200.0
    out_lo, out_hi = [], []
    for lo, hi, top in ((mean + lo_h, mean + hi_h, 179),
                        (*np.percentile(hsv[:, 1], [2, 98]), 255),
                        (*np.percentile(hsv[:, 2], [2, 98]), 255)):
        pad = 0.1 * (hi - lo) + 8
        out_lo.append(int(max(np.floor(lo - pad), 0)))
        out_hi.append(int(min(np.ceil(hi + pad), top)))
    return [out_lo, out_hi]


#: Colour clusters closer than this in (s cos h, s sin h, v) are one colour.
MERGE = 45.0


def suggest_hsv(frame_bgr: np.ndarray, calibration: Calibration, *, k: int = 6,
                seed: int = 0) -> dict[str, list[list[int]]]:
    """HSV bounds for ``chain_hsv`` and ``tracer_hsv`` from one frame, by colour clustering
    inside the arena.

    The clusters that hold more than a tenth of the arena are floor (uneven light splits it).
    Clusters closer than ``MERGE`` are merged first. Mixtures of two colours (the rims of
    objects) are thin and vanish under a 3 × 3 opening. Of the rest, the filament is the
    colour of the largest blobs (bots, or one worm), and the tracers the colour of the most
    blobs (at least five).

    Raises:
        ValueError: The colours do not separate into a filament and tracers.
    """
    inside = calibration.inside_mask(frame_bgr.shape[:2], 0.02) > 0
    hsv = cv2.cvtColor(frame_bgr, cv2.COLOR_BGR2HSV)
    pixels = hsv[inside]
    step = max(len(pixels) // 60000, 1)
    sample = _hsv_points(pixels[::step])
    criteria = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 50, 0.5)
    cv2.setRNGSeed(seed)
    _, _, centres = cv2.kmeans(sample, k, None, criteria, 3, cv2.KMEANS_PP_CENTERS)
    points = _hsv_points(pixels)
    label_of = np.argmin(((points[:, None, :] - centres[None]) ** 2).sum(axis=2), axis=1)
    # Clusters closer than MERGE are one colour (a dark colour's hue is noise, and light
    # varies): each takes the label of the first one it is close to.
    for c in range(k):
        for e in range(c):
            if np.linalg.norm(centres[c] - centres[e]) < MERGE:
                label_of[label_of == c] = e
                break
    image_labels = np.full(frame_bgr.shape[:2], -1, np.int64)
    image_labels[inside] = label_of
    counts = np.bincount(label_of, minlength=k)
    found = []  # (median blob area, blob count, cluster)
    for c in range(k):
        if counts[c] > 0.1 * len(pixels) or counts[c] < 30:
            continue
        mask = (image_labels == c).astype(np.uint8)
        mask = cv2.morphologyEx(mask, cv2.MORPH_OPEN, np.ones((3, 3), np.uint8))
        _, _, blob, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
        areas = blob[1:, cv2.CC_STAT_AREA]
        areas = areas[areas >= 9]
        if len(areas):
            found.append((float(np.median(areas)), len(areas), c))
    if not found:
        raise ValueError("every colour of the frame is floor")
    chain = max(found, key=lambda f: f[0])[2]
    rest = [f for f in found if f[2] != chain and f[1] >= 5]
    if not rest:
        raise ValueError("the frame's colours do not separate into a filament and tracers")
    # The tracers' colours: every cluster of about as many blobs as the most (a cube's top and
    # its lit bevel, a bead's body and its highlight); their core is the one farthest from
    # the floor.
    most = max(f[1] for f in rest)
    parts = [f[2] for f in rest if f[1] >= 0.5 * most]
    floor = counts > 0.1 * len(pixels)
    floor_centre = np.average(centres, axis=0, weights=np.where(floor, counts, 0))
    core = max(parts, key=lambda c: float(np.linalg.norm(centres[c] - floor_centre)))
    return {"chain_hsv": _bounds(pixels[label_of == chain]),
            "tracer_hsv": _between(pixels[label_of == core], pixels[floor[label_of]],
                                   pixels[label_of == chain])}


def _between(tracer: np.ndarray, floor: np.ndarray, chain: np.ndarray) -> list[list[int]]:
    """Tracer bounds as one types them between colours: open in saturation and value except
    in the channel where the tracers and the floor separate most, and there halfway between
    their medians (one channel only: under uneven light the other may split both); then,
    if the filament's colour would still pass, halfway between the tracers' and its median in
    the channel that tells them apart most. Hue is the tracers' own (:func:`_bounds`), all
    hues for greys.

    One colour cluster is often one face of a tracer (a cube's dark top and not its lit
    bevel, a bead's body and not its shaded rim): bounds from its own spread cut the rest of
    the tracer, and the counts with it.
    """
    hue = _bounds(tracer)
    low, high = [hue[0][0], 0, 0], [hue[1][0], 255, 255]
    gaps = []  # (gap between the 5–95 % ranges, channel, tracers below the floor)
    for channel in (1, 2):
        t_lo, t_hi = np.percentile(tracer[:, channel], [5, 95])
        f_lo, f_hi = np.percentile(floor[:, channel], [5, 95])
        gaps.append((max(f_lo - t_hi, t_lo - f_hi), channel, t_hi < f_lo))
    gap, channel, below = max(gaps)
    if gap > 0:  # the one channel that sets tracers apart from the floor most
        middle = int(round((np.median(tracer[:, channel]) + np.median(floor[:, channel])) / 2))
        if below:
            high[channel] = middle
        else:
            low[channel] = middle
    c_mid = np.median(chain, axis=0)
    inside = all(lo <= c <= hi for lo, c, hi in zip(low[1:], c_mid[1:], high[1:]))
    hue_in = low[0] <= c_mid[0] <= high[0]
    if inside and hue_in:
        t_mid = np.median(tracer, axis=0)
        channel = 1 + int(np.argmax(np.abs(c_mid[1:] - t_mid[1:])))
        middle = int(round((t_mid[channel] + c_mid[channel]) / 2))
        if c_mid[channel] > t_mid[channel]:
            high[channel] = min(high[channel], middle)
        else:
            low[channel] = max(low[channel], middle)
    return [low, high]


def measure_sizes(frame_bgr: np.ndarray, calibration: Calibration,
                  bounds: dict[str, list[list[int]]], *, square: bool = False) -> dict[str, Any]:
    """What a configuration needs besides the colours, measured on one frame with ``bounds``:
    ``tracer_diameter_m`` (from the median blob of one tracer's area: a disc's diameter, or a
    square's side with ``square``), and the filament's ``bead_diameter_m``, ``n_beads`` and
    ``system``: a chain of separate blobs of one size is a robot chain of that many bots, one
    blob a worm (its width from its area and perimeter; 16 midline points).

    Raises:
        ValueError: The frame shows no tracer or no filament in these bounds.
    """
    hsv = cv2.cvtColor(frame_bgr, cv2.COLOR_BGR2HSV)
    inside = calibration.inside_mask(frame_bgr.shape[:2], 0.02)
    m_per_px = calibration.metres_per_px

    def blobs(key: str) -> np.ndarray:
        mask = cv2.inRange(hsv, np.array(bounds[key][0], np.uint8),
                           np.array(bounds[key][1], np.uint8)) & inside
        _, _, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
        return stats[1:][stats[1:, cv2.CC_STAT_AREA] >= 9]

    tracers = blobs("tracer_hsv")[:, cv2.CC_STAT_AREA].astype(float)
    if not len(tracers):
        raise ValueError("no tracer in the suggested tracer_hsv")
    one = float(np.median(tracers[tracers <= 1.6 * np.median(tracers)]))
    side_px = np.sqrt(one) if square else np.sqrt(4 * one / np.pi)
    chain = blobs("chain_hsv")
    if not len(chain):
        raise ValueError("no filament in the suggested chain_hsv")
    areas = chain[:, cv2.CC_STAT_AREA].astype(float)
    big = areas[areas >= 0.5 * areas.max()]
    if len(big) >= 2:  # bots
        width_px, n_beads, system = float(np.sqrt(4 * np.median(big) / np.pi)), len(big), "robot"
    else:  # one body: w from area A and perimeter P of a band, P ≈ 2(L + w), A = L w
        mask = cv2.inRange(hsv, np.array(bounds["chain_hsv"][0], np.uint8),
                           np.array(bounds["chain_hsv"][1], np.uint8)) & inside
        contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
        body = max(contours, key=cv2.contourArea)
        area, half = cv2.contourArea(body), cv2.arcLength(body, True) / 2
        width_px = (half - np.sqrt(max(half * half - 4 * area, 0.0))) / 2
        n_beads, system = 16, "worm"
    return {"system": system, "tracer_diameter_m": float(side_px * m_per_px),
            "bead_diameter_m": float(width_px * m_per_px), "n_beads": int(n_beads)}


def check_output(path: Path, video: Path, suffixes: tuple[str, ...], *, force: bool,
                 keep: tuple[Path, ...] = ()) -> None:
    """Refuse an output that is the input video, a folder, of a type OpenCV cannot write, or
    that exists without ``force``.

    Raises:
        FilamentLabError: One line saying which.
    """
    from filament_lab_bags.errors import FilamentLabError
    from filament_lab_bags.writer import refuse_existing

    if path.suffix.lower() not in suffixes:
        raise FilamentLabError(f"{path}: write a {' or '.join(suffixes)} file")
    if path.exists() and path.resolve() == video.resolve():
        raise FilamentLabError(f"{path}: is the video being tracked")
    if path.is_dir():
        raise FilamentLabError(f"{path}: is a folder")
    refuse_existing(path, force=force, keep=(video, *keep), kind="file")


class Annotator:
    """Writes the annotated frames of a run to a video (OpenCV, mp4v)."""

    def __init__(self, path: Path, fps: float, shape: tuple[int, int]) -> None:
        self.path = path
        self.writer = cv2.VideoWriter(str(path), cv2.VideoWriter.fourcc(*"mp4v"), fps,
                                      (shape[1], shape[0]))
        if not self.writer.isOpened():
            from filament_lab_bags.errors import FilamentLabError

            raise FilamentLabError(f"{path}: cannot write a video here")

    def write(self, image: np.ndarray) -> None:
        self.writer.write(image)

    def close(self) -> None:
        self.writer.release()
