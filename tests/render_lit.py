"""A third renderer, written for the `--suggest-hsv` tests and never used to develop the tracker:
top-down footage under one slanted light, where a tracer is not one colour. Cubes have a dark
top and a lit bevel on the side facing the light and throw a soft shadow on the floor; beads are
bright with a highlight and a shaded rim; a band of the floor lies in shadow.

Three scenes (:data:`SCENES`): dark cubes on a light floor, light beads on a dark floor, and
yellow cubes half in shadow. The truth is the cluster sizes, which do not change: the filament
(a chain of bots) circles inside a ring the tracers keep out of.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

SIZE = 800
CENTRE = np.array([403.0, 396.0])
RADIUS = 360.0
ARENA_M = 1.2
M_PER_PX = ARENA_M / (2 * RADIUS)
D_PX = 15.0  # tracer side or diameter
BOT_PX = 30.0
SIZES = [1] * 12 + [2] * 5 + [3] * 3 + [4] * 2 + [5]


@dataclass(frozen=True)
class Look:
    """How one scene is lit and coloured (BGR, 0–255)."""

    floor_bgr: tuple[int, int, int]
    tracer_bgr: tuple[int, int, int]
    lit_bgr: tuple[int, int, int]       # the cube's lit bevel, or the bead's highlight
    rim_bgr: tuple[int, int, int]       # the bead's shaded rim (cubes: unused)
    bot_bgr: tuple[int, int, int]
    cubes: bool
    shadow_band: bool                   # a third of the floor in shadow (0.55 of the light)
    typed_chain: list[list[int]]        # the bounds a lab types for this footage
    typed_tracer: list[list[int]]


SCENES = {
    "dark cubes on a light floor": Look(
        floor_bgr=(214, 218, 222), tracer_bgr=(38, 34, 32), lit_bgr=(112, 108, 104),
        rim_bgr=(0, 0, 0), bot_bgr=(30, 110, 230), cubes=True, shadow_band=False,
        typed_chain=[[5, 120, 100], [25, 255, 255]], typed_tracer=[[0, 0, 0], [179, 90, 150]]),
    "light beads on a dark floor": Look(
        floor_bgr=(52, 48, 46), tracer_bgr=(226, 228, 230), lit_bgr=(252, 252, 252),
        rim_bgr=(150, 152, 156), bot_bgr=(60, 180, 40), cubes=False, shadow_band=False,
        typed_chain=[[45, 120, 80], [80, 255, 255]], typed_tracer=[[0, 0, 120], [179, 60, 255]]),
    "yellow cubes half in shadow": Look(
        floor_bgr=(150, 150, 150), tracer_bgr=(30, 200, 230), lit_bgr=(120, 240, 255),
        rim_bgr=(0, 0, 0), bot_bgr=(200, 60, 40), cubes=True, shadow_band=True,
        typed_chain=[[100, 120, 60], [130, 255, 255]], typed_tracer=[[15, 80, 60], [40, 255, 255]]),
}


@dataclass
class Truth:
    sizes: list[int]
    n_tracers: int
    config: dict          # every key but the HSV bounds
    typed: dict           # chain_hsv and tracer_hsv as a lab types them


def _light(shadow_band: bool) -> np.ndarray:
    """Light over the frame, shape (SIZE, SIZE): a gradient from the lamp's side, and a soft
    band of shadow across the arena if asked."""
    yy, xx = np.mgrid[0:SIZE, 0:SIZE].astype(np.float64)
    light = 1.05 - 0.12 * (xx + yy) / (2 * SIZE)
    if shadow_band:
        light *= 1 - 0.45 / (1 + np.exp(-(xx - 0.62 * SIZE) / 12.0))
    return light


def _layout(rng: np.random.Generator) -> list[np.ndarray]:
    """Clusters of touching tracers (centres, px), in the inner disc and the outer ring, clear
    of the bots' ring and of each other by two diameters."""
    placed: list[np.ndarray] = []
    for size in SIZES:
        for _ in range(2000):
            r = rng.choice([rng.uniform(40, 150), rng.uniform(270, RADIUS - 35)])
            a = rng.uniform(0, 2 * np.pi)
            anchor = CENTRE + r * np.array([np.cos(a), np.sin(a)])
            step = rng.uniform(0, 2 * np.pi)
            pts = [anchor]
            while len(pts) < size:  # a random walk of touching tracers
                step += rng.uniform(-1.0, 1.0)
                pts.append(pts[-1] + 1.02 * D_PX * np.array([np.cos(step), np.sin(step)]))
            pts = np.array(pts)
            own = np.hypot(*(pts[:, None] - pts[None]).transpose(2, 0, 1))
            if (own[np.triu_indices(size, 1)] < 1.0 * D_PX).any():
                continue
            if np.hypot(*(pts - CENTRE).T).max() > RADIUS - 30:
                continue
            if placed:
                others = np.vstack(placed)
                if np.hypot(*(pts[:, None] - others[None]).transpose(2, 0, 1)).min() < 2.6 * D_PX:
                    continue
            placed.append(pts)
            break
        else:
            raise RuntimeError("layout did not fit")
    return placed


def _paint_cube(img: np.ndarray, light: np.ndarray, c: np.ndarray, angle: float,
                look: Look) -> None:
    half = D_PX / 2
    corners = np.array([[-half, -half], [half, -half], [half, half], [-half, half]])
    rot = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    square = c + corners @ rot.T
    poly = np.round(square * 16).astype(np.int32)
    mask = np.zeros(img.shape[:2], np.uint8)
    cv2.fillPoly(mask, [poly], 255, lineType=cv2.LINE_AA, shift=4)
    # The lit bevel: the quarter of the square nearest the lamp (up and to the left).
    yy, xx = np.mgrid[0:SIZE, 0:SIZE]
    toward = ((xx - c[0]) * -0.707 + (yy - c[1]) * -0.707) > 0.22 * D_PX
    alpha = mask.astype(np.float64)[..., None] / 255.0
    colour = np.where(toward[..., None], look.lit_bgr, look.tracer_bgr) * light[..., None]
    img[:] = img * (1 - alpha) + colour * alpha


def _paint_bead(img: np.ndarray, light: np.ndarray, c: np.ndarray, look: Look) -> None:
    x0, y0 = int(c[0] - D_PX), int(c[1] - D_PX)
    n = int(2 * D_PX)
    sub = 4
    s = (np.arange(n * sub) + 0.5) / sub
    gx, gy = np.meshgrid(x0 - 0.5 + s - c[0], y0 - 0.5 + s - c[1])
    r = np.hypot(gx, gy) / (D_PX / 2)
    cover = (r < 1).reshape(n, sub, n, sub).mean(axis=(1, 3))[..., None]
    rc = np.clip(r, 0, 1).reshape(n, sub, n, sub).mean(axis=(1, 3))[..., None]
    hx, hy = gx + 0.25 * D_PX, gy + 0.25 * D_PX
    high = np.exp(-(hx**2 + hy**2) / (0.02 * D_PX**2)).reshape(n, sub, n, sub).mean(axis=(1, 3))
    shade = (np.array(look.tracer_bgr) * (1 - rc**3) + np.array(look.rim_bgr) * rc**3)
    shade = shade * (1 - high[..., None]) + np.array(look.lit_bgr) * high[..., None]
    shade = shade * light[y0:y0 + n, x0:x0 + n, None]
    box = img[y0:y0 + n, x0:x0 + n]
    box[:] = box * (1 - cover) + shade * cover


def render(path: Path, name: str, *, n_frames: int = 8, seed: int = 0) -> Truth:
    """Write an MJPG video of scene ``name`` and return its truth."""
    look = SCENES[name]
    rng = np.random.default_rng(seed)
    light = _light(look.shadow_band)
    clusters = _layout(rng)
    angles = rng.uniform(0, np.pi / 2, sum(SIZES))
    base = np.ones((SIZE, SIZE, 3)) * np.array(look.floor_bgr) * light[..., None]
    # Soft shadows of the tracers, cast away from the lamp.
    shadow = np.zeros((SIZE, SIZE), np.float64)
    for x, y in np.vstack(clusters):
        cv2.circle(shadow, (int(x + 0.35 * D_PX), int(y + 0.35 * D_PX)), int(0.6 * D_PX), 1.0, -1)
    shadow = cv2.GaussianBlur(shadow, (0, 0), 2.5)
    base *= (1 - 0.35 * np.clip(shadow, 0, 1))[..., None]
    cv2.circle(base, (int(CENTRE[0]), int(CENTRE[1])), int(RADIUS + 10), (40, 40, 40), 20,
               lineType=cv2.LINE_AA)
    base[np.hypot(*(np.mgrid[0:SIZE, 0:SIZE][::-1] - CENTRE[:, None, None])) > RADIUS + 20] = 90
    for k, (x, y) in enumerate(np.vstack(clusters)):
        if look.cubes:
            _paint_cube(base, light, np.array([x, y]), angles[k], look)
        else:
            _paint_bead(base, light, np.array([x, y]), look)
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), 20.0, (SIZE, SIZE))
    ring = 210.0
    for f in range(n_frames):
        img = base.copy()
        head = 0.4 + 0.05 * f
        for b in range(6):
            a = head - b * 1.1 * BOT_PX / ring
            x, y = CENTRE + ring * np.array([np.cos(a), np.sin(a)])
            cv2.circle(img, (int(round(x * 16)), int(round(y * 16))), int(BOT_PX / 2 * 16),
                       tuple(float(v) * float(light[int(y), int(x)]) for v in look.bot_bgr), -1,
                       lineType=cv2.LINE_AA, shift=4)
        noisy = img + rng.normal(0, 4.0, img.shape)
        writer.write(np.clip(noisy, 0, 255).astype(np.uint8))
    writer.release()
    config = {"system": "robot", "arena_diameter_m": ARENA_M,
              "tracer_diameter_m": D_PX * M_PER_PX, "bead_diameter_m": BOT_PX * M_PER_PX,
              "n_beads": 6, "tracer_shape": "square" if look.cubes else "disc"}
    return Truth(sizes=sorted(len(c) for c in clusters), n_tracers=sum(SIZES), config=config,
                 typed={"chain_hsv": look.typed_chain, "tracer_hsv": look.typed_tracer})
