"""Synthetic top-view videos of an arena with known truth, for the tracker's tests and benchmark.

The frames show a light floor under uneven light, a dark metal ring as the wall, dark tracers
(some touching in clusters of known size) and a filament of blue bots with gaps between them
gliding along an arc, head first. Gaussian sensor noise and a slight blur are added, and MJPG
compression adds its own artefacts.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

BOT_BGR = (200, 90, 30)      # blue: OpenCV hue ≈ 107
TRACER_BGR = (35, 35, 35)    # near black
CHAIN_HSV = [[95, 120, 80], [125, 255, 255]]
TRACER_HSV = [[0, 0, 0], [179, 255, 90]]


@dataclass
class Truth:
    """What the video shows, in pixels (column, row) and metres."""

    metres_per_px: float
    centre_px: tuple[float, float]
    radius_px: float
    tracers_px: np.ndarray
    cluster_sizes: list[int]
    beads_px: list[np.ndarray]  # per frame, head first
    config: dict


def wall_ring(img: np.ndarray, centre: np.ndarray, r_in: float, r_out: float,
              bgr: tuple[int, int, int]) -> np.ndarray:
    """The wall as an annulus whose inner edge lies at exactly ``r_in`` px (pixel coverage
    clip(r_in − r + ½) at pixel centres). OpenCV's thick ``circle`` puts the inner edge of a
    ring of radius R and thickness T about 0.9 px inside R − T/2, which made the truth's scale
    0.26 % off the wall as drawn."""
    yy, xx = np.indices(img.shape[:2], dtype=np.float64)
    r = np.hypot(xx - centre[0], yy - centre[1])
    cover = np.clip(r - r_in + 0.5, 0, 1) * np.clip(r_out - r + 0.5, 0, 1)
    out = img * (1 - cover[..., None]) + np.array(bgr, dtype=np.float64) * cover[..., None]
    return np.round(out).astype(np.uint8)


def _cluster_layout(rng: np.random.Generator, sizes: list[int], d: float, centre: np.ndarray,
                    radius: float, keep_out: tuple[float, float]) -> np.ndarray:
    """Clusters of touching tracers (rows at spacing d), every cluster at least 3 d from the
    others and out of the filament's band, so that the link rule sees exactly ``sizes``."""
    points = np.zeros((0, 2))
    for size in sizes:
        for _ in range(20_000):
            r = np.sqrt(rng.uniform(0.02, 0.8)) * radius
            phi = rng.uniform(0, 2 * np.pi)
            angle = rng.uniform(0, np.pi)
            anchor = centre + r * np.array([np.cos(phi), np.sin(phi)])
            row = anchor + np.arange(size)[:, None] * d * np.array([np.cos(angle), np.sin(angle)])
            radii = np.hypot(*(row - centre).T)
            if np.any((radii > keep_out[0] - 3 * d) & (radii < keep_out[1] + 3 * d)):
                continue
            if radii.max() > 0.9 * radius:
                continue
            if len(points):
                gaps = np.hypot(*(row[:, None] - points[None]).transpose(2, 0, 1))
                if gaps.min() < 3 * d:
                    continue
            points = np.vstack([points, row])
            break
        else:
            raise RuntimeError("the clusters do not fit; use fewer or a larger arena")
    return points


def render(path: Path, *, n_frames: int = 40, size: tuple[int, int] = (800, 800), seed: int = 0,
           n_bots: int = 8, noise: float = 6.0, curl: bool = False) -> Truth:
    """Write an MJPG video of a robot arena and return its truth.

    With ``curl`` the bots lie on a circle that tightens frame by frame until the head touches
    the tail (a self-touching filament) and stays touching, while the chain moves head first.
    """
    rng = np.random.default_rng(seed)
    width, height = size
    centre = np.array([width / 2 + 7.0, height / 2 - 5.0])
    radius = 0.45 * min(size)
    scale = 0.6 / radius  # a 1.2 m arena
    bot_px = 0.045 / scale
    tracer_px = 0.020 / scale
    orbit = 0.55 * radius
    sizes = [1] * 14 + [2] * 4 + [3] * 3 + [4] * 2
    tracers = _cluster_layout(rng, sizes, tracer_px, centre, radius,
                              (orbit - bot_px, orbit + bot_px))
    yy, xx = np.mgrid[0:height, 0:width]
    light = 215 + 30 * (xx / width) - 20 * (yy / height)  # uneven light
    spacing = bot_px + 0.10 * bot_px  # gaps between bots
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), 20.0, size)
    beads_per_frame = []
    for k in range(n_frames):
        frame = np.repeat(light[:, :, None], 3, axis=2)
        head_angle = 0.6 + 0.02 * k
        if curl:
            # Fraction of a full turn: from an open arc to the head touching the tail (at 0.985
            # the gap between them is well inside the closing that bridges gaps between bots).
            closing = 0.70 + 0.285 * min(k / (0.6 * n_frames), 1.0)
            rho = n_bots * spacing / (2 * np.pi * closing)
            hub = centre + np.array([0.25 * radius, 0.0])
            angles = head_angle + 0.04 * k - np.arange(n_bots) * spacing / rho
            beads = hub + rho * np.column_stack([np.cos(angles), np.sin(angles)])
        else:
            angles = head_angle - np.arange(n_bots) * spacing / orbit
            beads = centre + orbit * np.column_stack([np.cos(angles), np.sin(angles)])
        beads_per_frame.append(beads)
        img = np.clip(frame, 0, 255).astype(np.uint8)
        img = wall_ring(img, centre, radius, radius + 18, (60, 60, 60))
        for x, y in tracers:
            cv2.circle(img, (int(round(x * 16)), int(round(y * 16))),
                       int(round(tracer_px / 2 * 16)), TRACER_BGR, -1, lineType=cv2.LINE_AA,
                       shift=4)
        for x, y in beads:
            cv2.circle(img, (int(round(x * 16)), int(round(y * 16))), int(round(bot_px / 2 * 16)),
                       BOT_BGR, -1, lineType=cv2.LINE_AA, shift=4)
        noisy = img.astype(np.float64) + rng.normal(0, noise, img.shape)
        img = cv2.GaussianBlur(np.clip(noisy, 0, 255).astype(np.uint8), (3, 3), 0)
        writer.write(img)
    writer.release()
    config = {"system": "robot", "arena_diameter_m": 1.2, "tracer_diameter_m": 0.020,
              "bead_diameter_m": 0.045, "n_beads": n_bots, "chain_hsv": CHAIN_HSV,
              "tracer_hsv": TRACER_HSV}
    return Truth(scale, (float(centre[0]), float(centre[1])), radius, tracers, sizes,
                 beads_per_frame, config)


WORM_BGR = (40, 45, 70)        # dark brown
GRAIN_BGR = (120, 165, 200)    # tan sand
WORM_HSV = [[0, 0, 0], [179, 255, 110]]
GRAIN_HSV = [[5, 60, 120], [30, 255, 235]]


def _ring_track(u: np.ndarray, hub: np.ndarray, ring_r: float) -> np.ndarray:
    """A track that runs straight (u < 0) into a circle (u ≥ 0, anticlockwise) at its bottom."""
    angle = -np.pi / 2 + np.maximum(u, 0.0) / ring_r
    on_ring = hub + ring_r * np.column_stack([np.cos(angle), np.sin(angle)])
    on_line = hub + np.column_stack([u, np.full_like(u, -ring_r)])
    return np.where((u < 0)[:, None], on_line, on_ring)


def render_worm(path: Path, *, n_frames: int = 40, size: tuple[int, int] = (800, 800),
                seed: int = 1, n_points: int = 30, noise: float = 5.0,
                curl: bool = False) -> Truth:
    """A 35 mm dish at 20 fps: a thin dark worm slithering among 0.7 mm sand grains.

    With ``curl`` the worm slides along a fixed track, a straight run into a circle 2 % longer
    than the worm: it enters the circle, its head comes round to its tail, and from about
    the middle of the video it lies in a closed ring that keeps turning (a self-touching
    worm; every point of the body moves along the body at the same speed).
    """
    rng = np.random.default_rng(seed)
    width, height = size
    centre = np.array([width / 2 - 4.0, height / 2 + 6.0])
    radius = 0.46 * min(size)
    scale = 0.0175 / radius
    grain_px = 0.0007 / scale
    worm_px = 0.0008 / scale
    length_px = 0.020 / scale
    sizes = [1] * 20 + [2] * 5 + [3] * 3
    orbit = 0.5 * radius
    grains = _cluster_layout(rng, sizes, grain_px, centre, radius,
                             (orbit - 0.2 * radius, orbit + 0.2 * radius))
    yy, xx = np.mgrid[0:height, 0:width]
    light = 235 - 18 * ((xx - width / 2) ** 2 + (yy - height / 2) ** 2) / (width / 2) ** 2
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), 20.0, size)
    bodies = []
    s = np.linspace(0, length_px, 400)
    ring_r = 1.02 * length_px / (2 * np.pi)
    hub = centre + np.array([0.1 * radius, 0.05 * radius])
    for k in range(n_frames):
        if curl:
            # Head at track position u_head; the ring closes when u_head reaches length_px.
            u_head = length_px * (0.5 + k / (0.5 * n_frames) * 0.5)
            body = _ring_track(u_head - s, hub, ring_r)
        else:
            head = 0.3 + 0.012 * k
            phase = s / orbit
            wave = 0.06 * radius * np.sin(2 * np.pi * (s / (0.5 * length_px)) - 0.4 * k)
            r = orbit + wave
            angle = head - phase
            body = centre + np.column_stack([r * np.cos(angle), r * np.sin(angle)])
        arc = np.concatenate([[0], np.cumsum(np.hypot(*np.diff(body, axis=0).T))])
        pick = np.interp(np.linspace(0, arc[-1], n_points), arc, np.arange(len(body)))
        bodies.append(np.column_stack([np.interp(pick, np.arange(len(body)), body[:, 0]),
                                       np.interp(pick, np.arange(len(body)), body[:, 1])]))
        img = np.clip(np.repeat(light[:, :, None], 3, axis=2), 0, 255).astype(np.uint8)
        img = wall_ring(img, centre, radius, radius + 12, (90, 90, 90))
        for x, y in grains:
            cv2.circle(img, (int(round(x * 16)), int(round(y * 16))),
                       int(round(grain_px / 2 * 16)), GRAIN_BGR, -1, cv2.LINE_AA, shift=4)
        cv2.polylines(img, [np.round(body * 16).astype(np.int32)], False, WORM_BGR,
                      int(round(worm_px)), cv2.LINE_AA, shift=4)
        noisy = img.astype(np.float64) + rng.normal(0, noise, img.shape)
        writer.write(cv2.GaussianBlur(np.clip(noisy, 0, 255).astype(np.uint8), (3, 3), 0))
    writer.release()
    config = {"system": "worm", "arena_diameter_m": 0.035, "tracer_diameter_m": 0.0007,
              "bead_diameter_m": 0.0008, "n_beads": n_points, "chain_hsv": WORM_HSV,
              "tracer_hsv": GRAIN_HSV, "gap_close": 0.3}
    return Truth(scale, (float(centre[0]), float(centre[1])), radius, grains, sizes, bodies,
                 config)
