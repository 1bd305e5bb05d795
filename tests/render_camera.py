"""A second renderer for the tracker's tests: a camera over an arena, varying what cameras vary.

It shares nothing with ``render_arena.py`` or the tracker. The scene lives in metres: a floor
under a light field, a dark wall, tracers (discs or squares, at any rotation, of any size
around the configured one, in compact clusters touching at faces and at corners) and a
filament that follows its own trail through the arena and pushes the tracers in its way, or
hides part of them. It is drawn by coverage in numpy on a grid ``oversample`` times finer than
the camera's pixels, and seen through a pinhole camera that may be tilted and have a
distorted lens (OpenCV's radial–tangential model, inverted here by fixed-point iteration).
Then come motion blur (sub-frames averaged), sensor noise and MJPG compression.

The truth is kept in metres in the arena frame (x right, y up, origin at the centre), per
frame, with the cluster sizes computed by scipy from the true centres.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path

import cv2
import numpy as np

FLOOR_BGR = (205, 215, 220)
WALL_BGR = (55, 55, 60)
BOT_BGR = (190, 80, 25)
WORM_BGR = (40, 45, 70)
#: Dark tracers and their HSV bounds; tracer_bgr is a field of Scene, so a test can set others.
DARK_TRACER_BGR = (40, 38, 36)
GRAIN_BGR = (120, 165, 200)   # tan sand


@dataclass(frozen=True)
class Scene:
    """What is in front of the camera, and the camera.

    Lengths in metres unless named otherwise; angles in degrees.
    """

    system: str = "robot"
    arena_diameter_m: float = 1.2
    tracer_diameter_m: float = 0.020     # as configured
    size_factor: float = 1.0             # true tracer size / configured
    polydispersity: float = 0.02         # relative spread of single tracer sizes
    tracer_shape: str = "square"
    rotate: bool = True                  # squares at random rotations (per cluster)
    n_tracers: int = 160
    max_cluster: int = 8
    corner_contacts: bool = True         # squares also touching at corners only
    tracer_bgr: tuple[int, int, int] = DARK_TRACER_BGR
    floor_bgr: tuple[int, int, int] = FLOOR_BGR
    bead_diameter_m: float = 0.045       # bot diameter, or worm width
    n_beads: int = 10
    worm_length_m: float = 0.020
    speed_beads_per_frame: float = 0.3
    push: bool = True                    # the filament pushes tracers out of its way
    hide: float = 0.0                    # fraction of a tracer's diameter it may cover
    light: float = 0.25                  # relative amplitude of the uneven light field
    shadow: bool = False                 # the filament casts a shadow
    blur_subframes: int = 1              # motion blur: sub-frames averaged per frame
    exposure: float = 0.8                # fraction of the frame interval the shutter is open
    noise: float = 4.0                   # sensor noise σ (grey levels)
    size_px: int = 800
    fill: float = 0.9                    # arena diameter / image size at zero tilt
    tilt_deg: float = 0.0
    dist: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0, 0.0)
    height_diameters: float = 1.5        # camera height in arena diameters
    oversample: int = 3
    fps: float = 20.0
    seed: int = 0

    @property
    def radius_m(self) -> float:
        return self.arena_diameter_m / 2

    @property
    def focal_px(self) -> float:
        return self.fill * self.size_px * self.height_diameters

    def camera_matrix(self) -> np.ndarray:
        c = (self.size_px - 1) / 2
        return np.array([[self.focal_px, 0, c + 6.5], [0, self.focal_px, c - 4.5], [0, 0, 1]])


@dataclass
class Truth:
    """Per frame: tracer centres (m, arena frame), their cluster sizes, the filament (m, head
    first), and the configuration a lab would write for this scene."""

    scene: Scene
    tracers_m: list[np.ndarray] = field(default_factory=list)
    cluster_sizes: list[list[int]] = field(default_factory=list)
    beads_m: list[np.ndarray] = field(default_factory=list)
    body_m: list[np.ndarray] = field(default_factory=list)  # the body densely (worm: 200 points)
    hidden: list[np.ndarray] = field(default_factory=list)  # fraction of each tracer covered
    diameters_m: np.ndarray | None = None
    config: dict = field(default_factory=dict)

    @property
    def link_m(self) -> float:
        """The pinned link distance, 1.2 tracer diameters, of the tracers as they are."""
        return 1.2 * self.scene.tracer_diameter_m * self.scene.size_factor


# --- the scene -----------------------------------------------------------------------------

def cluster_labels(points_m: np.ndarray, link_m: float) -> np.ndarray:
    """Cluster label of each centre: connected components of centres closer than ``link_m``
    (scipy), shape (n,)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    n = len(points_m)
    if n == 0:
        return np.zeros(0, dtype=np.int64)
    pairs = cKDTree(points_m).query_pairs(link_m, output_type="ndarray")
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    return connected_components(graph, directed=False)[1]


def cluster_sizes(points_m: np.ndarray, link_m: float) -> list[int]:
    """Sizes of the clusters of :func:`cluster_labels`, sorted."""
    labels = cluster_labels(points_m, link_m)
    return sorted(np.bincount(labels).tolist()) if len(labels) else []


def _cluster_shape(rng: np.random.Generator, size: int, scene: Scene) -> np.ndarray:
    """Lattice sites (in units of d) of one compact cluster grown site by site: a square
    lattice for squares (faces, and corners when allowed), a triangular one for discs."""
    if scene.tracer_shape == "square":
        steps = [(1, 0), (-1, 0), (0, 1), (0, -1)]
        if scene.corner_contacts:
            steps += [(1, 1), (1, -1), (-1, 1), (-1, -1)]
        basis = np.array([[1.0, 0.0], [0.0, 1.0]])
    else:
        steps = [(1, 0), (-1, 0), (0, 1), (0, -1), (1, -1), (-1, 1)]
        basis = np.array([[1.0, 0.0], [0.5, np.sqrt(3) / 2]])
    sites = [(0, 0)]
    while len(sites) < size:
        i, j = sites[rng.integers(len(sites))]
        di, dj = steps[rng.integers(len(steps))]
        if (i + di, j + dj) not in sites:
            sites.append((i + di, j + dj))
    xy = np.array(sites, dtype=np.float64) @ basis
    return xy - xy.mean(axis=0)


def _sizes(rng: np.random.Generator, n: int, largest: int) -> list[int]:
    """Cluster sizes summing to n, P(s) ∝ s^-1.3 up to ``largest`` (many singles)."""
    s = np.arange(1, largest + 1)
    p = s**-1.3 / (s**-1.3).sum()
    out: list[int] = []
    while sum(out) < n:
        out.append(int(min(rng.choice(s, p=p), n - sum(out))))
    return out


def _trail(scene: Scene) -> tuple[np.ndarray, np.ndarray]:
    """The filament's path: a closed meandering loop, sampled densely, and its arc length."""
    phi = np.linspace(0, 2 * np.pi, 4000)
    r = scene.radius_m * (0.52 + 0.12 * np.sin(3 * phi))
    path = np.column_stack([r * np.cos(phi), r * np.sin(phi)])
    arc = np.concatenate([[0], np.cumsum(np.hypot(*np.diff(path, axis=0).T))])
    return path, arc


def _on_trail(path: np.ndarray, arc: np.ndarray, u: np.ndarray) -> np.ndarray:
    u = np.mod(u, arc[-1])
    return np.column_stack([np.interp(u, arc, path[:, 0]), np.interp(u, arc, path[:, 1])])


def _body(scene: Scene, path: np.ndarray, arc: np.ndarray, u_head: float) -> np.ndarray:
    """Bead centres (robot: bots 1.1 b apart) or body points (worm), head first, m."""
    if scene.system == "robot":
        return _on_trail(path, arc, u_head - 1.1 * scene.bead_diameter_m
                         * np.arange(scene.n_beads))
    return _on_trail(path, arc, u_head - np.linspace(0, scene.worm_length_m, 200))


def _push(tracers: np.ndarray, diam: np.ndarray, body: np.ndarray, scene: Scene) -> None:
    """Tracers overlapping the body more than ``hide`` of their diameter are moved out along
    the line from the nearest body point; then tracer overlaps are relaxed and tracers kept
    inside the wall (in place)."""
    from scipy.spatial import cKDTree

    half = scene.bead_diameter_m / 2
    for _ in range(3):
        dist, idx = cKDTree(body).query(tracers)
        contact = half + diam / 2 * (1 - 2 * scene.hide)
        inside = dist < contact
        if not inside.any():
            break
        away = tracers[inside] - body[idx[inside]]
        norm = np.maximum(np.hypot(*away.T), 1e-12)[:, None]
        tracers[inside] = body[idx[inside]] + away / norm * contact[inside, None]
    for _ in range(20):
        pairs = cKDTree(tracers).query_pairs(diam.max(), output_type="ndarray")
        if not len(pairs):
            break
        a, b = pairs[:, 0], pairs[:, 1]
        gap = tracers[b] - tracers[a]
        dist = np.maximum(np.hypot(*gap.T), 1e-12)
        need = 0.5 * (diam[a] + diam[b])
        over = dist < need * 0.999
        if not over.any():
            break
        shift = (gap[over] / dist[over, None]) * ((need[over] - dist[over]) / 2)[:, None]
        np.add.at(tracers, a[over], -shift)
        np.add.at(tracers, b[over], shift)
    r = np.hypot(*tracers.T)
    limit = scene.radius_m - diam / 2
    out = r > limit
    tracers[out] *= (limit[out] / r[out])[:, None]


def _layout(rng: np.random.Generator, scene: Scene, keep_out: np.ndarray
            ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Tracer centres (m), diameters (m) and rotations (rad): clusters at least 1.6 d apart
    from each other and out of the filament's first position."""
    from scipy.spatial import cKDTree

    d = scene.tracer_diameter_m * scene.size_factor
    points = np.zeros((0, 2))
    angles = np.zeros(0)
    body_tree = cKDTree(keep_out)
    for size in _sizes(rng, scene.n_tracers, scene.max_cluster):
        for _ in range(5000):
            angle = rng.uniform(0, np.pi / 2) if scene.rotate else 0.0
            rot = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
            centre = np.sqrt(rng.uniform(0, 0.88**2)) * scene.radius_m * np.array(
                [np.cos(p := rng.uniform(0, 2 * np.pi)), np.sin(p)])
            shape = centre + d * _cluster_shape(rng, size, scene) @ rot.T
            if np.hypot(*shape.T).max() > scene.radius_m - 1.5 * d:
                continue
            if body_tree.query(shape)[0].min() < scene.bead_diameter_m / 2 + 1.5 * d:
                continue
            if len(points) and cKDTree(points).query(shape)[0].min() < 1.6 * d:
                continue
            points = np.vstack([points, shape])
            angles = np.concatenate([angles, np.full(size, angle)])
            break
        else:
            raise RuntimeError("the tracers do not fit; use fewer")
    diam = d * (1 + scene.polydispersity * rng.uniform(-1, 1, len(points)))
    return points, diam, angles


# --- drawing -------------------------------------------------------------------------------

class _Canvas:
    """A top view of the floor in metres on a fine grid (``res_m`` per sample)."""

    def __init__(self, scene: Scene) -> None:
        self.scene = scene
        extent = 1.12 * scene.radius_m
        # Samples per metre: ``oversample`` per camera pixel at the arena's centre.
        self.res_m = scene.arena_diameter_m / (scene.fill * scene.size_px * scene.oversample)
        self.n = int(np.ceil(2 * extent / self.res_m))
        self.extent = self.n * self.res_m / 2
        centres = (np.arange(self.n) + 0.5) * self.res_m - self.extent
        self.x = centres
        self.y = -centres  # row 0 at the top (largest y)
        xx = (self.x / scene.radius_m).astype(np.float32)[None, :]  # in arena radii
        yy = (self.y / scene.radius_m).astype(np.float32)[:, None]
        r2 = xx * xx + yy * yy
        base = np.empty((self.n, self.n, 3), np.float32)
        base[:] = np.array(scene.floor_bgr, np.float32)
        base[r2 >= 1] = np.array(WALL_BGR, np.float32)
        self.base = base
        # Light: a gradient across the arena and a fall-off towards the rim.
        grad = xx * 0.6 - yy * 0.4
        self.light = 1 + np.float32(scene.light) * (0.5 * grad - 0.6 * r2 + 0.3)

    def _box(self, x: float, y: float, half: float) -> tuple[slice, slice, np.ndarray, np.ndarray]:
        c0 = max(int((x - half + self.extent) / self.res_m), 0)
        c1 = min(int((x + half + self.extent) / self.res_m) + 2, self.n)
        r0 = max(int((self.extent - y - half) / self.res_m), 0)
        r1 = min(int((self.extent - y + half) / self.res_m) + 2, self.n)
        gx, gy = np.meshgrid(self.x[c0:c1] - x, self.y[r0:r1] - y)
        return slice(r0, r1), slice(c0, c1), gx, gy

    def tracer(self, img: np.ndarray, x: float, y: float, diam: float, angle: float) -> None:
        rows, cols, gx, gy = self._box(x, y, diam)
        if self.scene.tracer_shape == "square":
            u = gx * np.cos(angle) + gy * np.sin(angle)
            v = -gx * np.sin(angle) + gy * np.cos(angle)
            inside = (np.abs(u) < diam / 2) & (np.abs(v) < diam / 2)
        else:
            inside = gx * gx + gy * gy < (diam / 2) ** 2
        img[rows, cols][inside] = np.array(self.scene.tracer_bgr, np.float32)

    def body_mask(self, points: np.ndarray, offset: np.ndarray | None = None) -> np.ndarray:
        """Fine-grid mask of the filament (bots as discs, a worm as a thick curve)."""
        mask = np.zeros((self.n, self.n), bool)
        half = self.scene.bead_diameter_m / 2
        pts = points if offset is None else points + offset
        if self.scene.system == "robot":
            for x, y in pts:
                rows, cols, gx, gy = self._box(x, y, half)
                mask[rows, cols] |= gx * gx + gy * gy < half * half
        else:
            for (x0, y0), (x1, y1) in zip(pts[:-1], pts[1:]):
                rows, cols, gx, gy = self._box(0.5 * (x0 + x1), 0.5 * (y0 + y1),
                                               half + np.hypot(x1 - x0, y1 - y0))
                gx, gy = gx + 0.5 * (x0 + x1) - x0, gy + 0.5 * (y0 + y1) - y0
                ex, ey = x1 - x0, y1 - y0
                t = np.clip((gx * ex + gy * ey) / max(ex * ex + ey * ey, 1e-30), 0, 1)
                mask[rows, cols] |= (gx - t * ex) ** 2 + (gy - t * ey) ** 2 < half * half
        return mask

    def draw(self, tracers: np.ndarray, diam: np.ndarray, angles: np.ndarray,
             body: np.ndarray) -> np.ndarray:
        img = self.base.copy()
        for (x, y), dd, a in zip(tracers, diam, angles):
            self.tracer(img, x, y, dd, a)
        if self.scene.shadow:
            shade = self.body_mask(body, offset=np.array([0.35, -0.25])
                                   * self.scene.bead_diameter_m)
            img[shade] *= 0.55
        colour = BOT_BGR if self.scene.system == "robot" else WORM_BGR
        img[self.body_mask(body)] = np.array(colour, np.float32)
        return img * self.light[..., None]


# --- the camera ----------------------------------------------------------------------------

def _rotation(scene: Scene) -> np.ndarray:
    """World → camera: looking straight down (x right, image rows towards −y), then tilted
    about the camera's x axis."""
    down = np.array([[1.0, 0, 0], [0, -1.0, 0], [0, 0, -1.0]])
    t = np.radians(scene.tilt_deg)
    tilt = np.array([[1, 0, 0], [0, np.cos(t), -np.sin(t)], [0, np.sin(t), np.cos(t)]])
    return tilt @ down


def _distort(xn: np.ndarray, yn: np.ndarray, dist: tuple[float, ...]) -> tuple[np.ndarray,
                                                                                  np.ndarray]:
    k1, k2, p1, p2, k3 = (tuple(dist) + (0.0,) * 5)[:5]
    r2 = xn * xn + yn * yn
    radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3))
    xd = xn * radial + 2 * p1 * xn * yn + p2 * (r2 + 2 * xn * xn)
    yd = yn * radial + p1 * (r2 + 2 * yn * yn) + 2 * p2 * xn * yn
    return xd, yd


def _undistort(scene: Scene, u: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pixels → normalised undistorted coordinates: Newton's method on the lens model (OpenCV's
    model, not its code) with its analytic Jacobian, until no coordinate moves by 1e-13.
    In blocks of rows: whole-image temporaries (tens of MB each) made this the tests' slowest
    step."""
    k = scene.camera_matrix()
    xd, yd = (u - k[0, 2]) / k[0, 0], (v - k[1, 2]) / k[1, 1]
    if not any(scene.dist):
        return xd, yd
    xn, yn = np.empty_like(xd), np.empty_like(yd)
    rows = max(1, 65536 // max(1, xd.shape[-1]))
    for start in range(0, xd.shape[0], rows):
        block = slice(start, start + rows)
        xn[block], yn[block] = _newton(xd[block], yd[block], scene.dist)
    return xn, yn


def _newton(xd: np.ndarray, yd: np.ndarray, dist: tuple[float, ...]) -> tuple[np.ndarray,
                                                                               np.ndarray]:
    k1, k2, p1, p2, k3 = (tuple(dist) + (0.0,) * 5)[:5]
    xn, yn = xd.copy(), yd.copy()
    for _ in range(30):
        ex, ey = _distort(xn, yn, dist)
        fx, fy = ex - xd, ey - yd
        r2 = xn * xn + yn * yn
        radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3))
        slope = k1 + r2 * (2 * k2 + 3 * k3 * r2)  # d radial / d r²
        cross = 2 * xn * yn * slope + 2 * p1 * xn + 2 * p2 * yn
        jxx = radial + 2 * xn * xn * slope + 2 * p1 * yn + 6 * p2 * xn
        jyy = radial + 2 * yn * yn * slope + 6 * p1 * yn + 2 * p2 * xn
        det = jxx * jyy - cross * cross
        step_x, step_y = (jyy * fx - cross * fy) / det, (jxx * fy - cross * fx) / det
        xn, yn = xn - step_x, yn - step_y
        if max(np.abs(step_x).max(), np.abs(step_y).max()) < 1e-13:
            break
    return xn, yn


def _camera_centre(scene: Scene) -> np.ndarray:
    """Where the camera is (m): its optical axis passes through the arena's centre."""
    axis = _rotation(scene).T @ np.array([0.0, 0.0, 1.0])
    return -scene.height_diameters * scene.arena_diameter_m * axis


def project(scene: Scene, points_m: np.ndarray) -> np.ndarray:
    """Floor points (m, arena frame) → image pixels (column, row), through tilt and lens."""
    pts = np.column_stack([points_m, np.zeros(len(points_m))])
    cam = (pts - _camera_centre(scene)) @ _rotation(scene).T
    xd, yd = _distort(cam[:, 0] / cam[:, 2], cam[:, 1] / cam[:, 2], scene.dist)
    k = scene.camera_matrix()
    return np.column_stack([k[0, 0] * xd + k[0, 2], k[1, 1] * yd + k[1, 2]])


def _floor_of_pixels(scene: Scene, u: np.ndarray, v: np.ndarray) -> tuple[np.ndarray,
                                                                         np.ndarray]:
    """Image pixels → the floor points they see (m): undistorted by fixed-point iteration,
    then the ray intersected with the floor."""
    xn, yn = _undistort(scene, u, v)
    rot = _rotation(scene)  # the ray R^T (xn, yn, 1), one component at a time
    ray_x, ray_y, ray_z = (xn * rot[0, i] + yn * rot[1, i] + rot[2, i] for i in range(3))
    c = _camera_centre(scene)
    t = -c[2] / ray_z
    return c[0] + t * ray_x, c[1] + t * ray_y


class _Lens:
    """Maps the fine top view onto the camera's pixels, ``oversample`` samples per pixel
    averaged (area sampling)."""

    def __init__(self, scene: Scene, canvas: _Canvas) -> None:
        s, n = scene.oversample, scene.size_px
        sub = (np.arange(n * s) + 0.5) / s - 0.5
        u, v = np.meshgrid(sub, sub)
        x, y = _floor_of_pixels(scene, u, v)
        self.map_x = ((x + canvas.extent) / canvas.res_m - 0.5).astype(np.float32)
        self.map_y = ((canvas.extent - y) / canvas.res_m - 0.5).astype(np.float32)
        self.scene = scene

    def image(self, top: np.ndarray) -> np.ndarray:
        fine = cv2.remap(top, self.map_x, self.map_y, cv2.INTER_LINEAR,
                         borderMode=cv2.BORDER_CONSTANT, borderValue=WALL_BGR)
        n = self.scene.size_px
        return cv2.resize(fine, (n, n), interpolation=cv2.INTER_AREA)


def render(path: Path, scene: Scene, *, n_frames: int = 30) -> Truth:
    """Write an MJPG video of ``scene`` and return its truth."""
    rng = np.random.default_rng(scene.seed)
    path_m, arc = _trail(scene)
    u_head = 0.37 * arc[-1]
    step = scene.speed_beads_per_frame * scene.bead_diameter_m
    tracers, diam, angles = _layout(rng, scene, _body(scene, path_m, arc, u_head))
    canvas = _Canvas(scene)
    lens = _Lens(scene, canvas)
    truth = Truth(scene=scene, diameters_m=diam)
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), scene.fps,
                             (scene.size_px, scene.size_px))
    for _ in range(n_frames):
        subs = []
        for j in range(scene.blur_subframes):
            frac = scene.exposure * (j + 0.5) / scene.blur_subframes - 0.5 * scene.exposure
            body = _body(scene, path_m, arc, u_head + frac * step)
            if scene.push:
                _push(tracers, diam, body, scene)
            subs.append(lens.image(canvas.draw(tracers, diam, angles, body)))
        frame = np.mean(subs, axis=0)
        frame += rng.normal(0, scene.noise, frame.shape)
        writer.write(np.clip(np.round(frame), 0, 255).astype(np.uint8))
        body = _body(scene, path_m, arc, u_head)
        truth.tracers_m.append(tracers.copy())
        truth.cluster_sizes.append(cluster_sizes(tracers, truth.link_m))
        truth.beads_m.append(body if scene.system == "robot" else _resample(body,
                                                                            scene.n_beads))
        truth.body_m.append(body)
        truth.hidden.append(_hidden_fraction(tracers, diam, body, scene))
        u_head += step
    writer.release()
    truth.config = config_for(scene)
    return truth


def _resample(points: np.ndarray, n: int) -> np.ndarray:
    arc = np.concatenate([[0], np.cumsum(np.hypot(*np.diff(points, axis=0).T))])
    at = np.linspace(0, arc[-1], n)
    return np.column_stack([np.interp(at, arc, points[:, 0]), np.interp(at, arc, points[:, 1])])


def _hidden_fraction(tracers: np.ndarray, diam: np.ndarray, body: np.ndarray,
                     scene: Scene) -> np.ndarray:
    """How deep the body reaches into each tracer, as a fraction of its diameter (0: free)."""
    from scipy.spatial import cKDTree

    dist, _ = cKDTree(body).query(tracers)
    return np.clip((scene.bead_diameter_m / 2 + diam / 2 - dist) / diam, 0, 1)


def _hsv(bgr: tuple[int, int, int]) -> tuple[int, int, int]:
    h, s, v = cv2.cvtColor(np.uint8([[bgr]]), cv2.COLOR_BGR2HSV)[0, 0]
    return int(h), int(s), int(v)


def hsv_bounds(bgr: tuple[int, int, int], floor_bgr: tuple[int, int, int]) -> list[list[int]]:
    """HSV bounds a lab would choose for an object against the floor: for a dark object,
    anything darker than halfway to the floor in shade; else its hue ± 12, a saturation above
    halfway between the floor's and its own (light changes brightness, not saturation) and at
    least half its brightness."""
    h, s, v = _hsv(bgr)
    _, fs, fv = _hsv(floor_bgr)
    if v < 0.5 * fv:
        return [[0, 0, 0], [179, 255, int((v + 0.75 * fv) / 2)]]
    return [[max(h - 12, 0), (s + fs) // 2, v // 2], [min(h + 12, 179), 255, 255]]


def config_for(scene: Scene) -> dict:
    """The tracking configuration a lab would write: configured sizes, not the true ones, and
    no ``tracer_shape`` (the default)."""
    chain = BOT_BGR if scene.system == "robot" else WORM_BGR
    config = {"system": scene.system, "arena_diameter_m": scene.arena_diameter_m,
              "tracer_diameter_m": scene.tracer_diameter_m,
              "bead_diameter_m": scene.bead_diameter_m, "n_beads": scene.n_beads,
              "chain_hsv": hsv_bounds(chain, scene.floor_bgr),
              "tracer_hsv": hsv_bounds(scene.tracer_bgr, scene.floor_bgr)}
    if scene.system == "worm":
        config["gap_close"] = 0.3
    return config


def board_views(scene: Scene, directory: Path, *, n: int = 10, square_m: float = 0.05,
                pattern: tuple[int, int] = (9, 6)) -> list[Path]:
    """Images of a checkerboard held in front of the same camera at ``n`` poses (PNG)."""
    rng = np.random.default_rng(scene.seed + 100)
    k = scene.camera_matrix()
    cols, rows = pattern
    size = scene.size_px
    sub = np.arange(size, dtype=np.float64)
    u, v = np.meshgrid(sub, sub)
    paths = []
    xn, yn = _undistort(scene, u, v)  # the same camera for every view
    for i in range(n):
        rvec = rng.uniform(-0.35, 0.35, 3)
        rot, _ = cv2.Rodrigues(rvec)
        centre = np.array([cols / 2 * square_m, rows / 2 * square_m, 0.0])
        distance = k[0, 0] * (cols + 2) * square_m / (0.7 * size)
        tvec = np.array([rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), 1.0]) * [
            distance, distance, distance] - rot @ centre
        plane = np.linalg.inv(np.column_stack([rot[:, 0], rot[:, 1], tvec]))
        board = np.einsum("ij,jhw->ihw", plane, np.stack([xn, yn, np.ones_like(xn)]))
        bx, by = board[0] / board[2], board[1] / board[2]
        inside = (bx > -square_m) & (bx < cols * square_m) & (by > -square_m) & (
            by < rows * square_m)
        dark = ((np.floor(bx / square_m) + np.floor(by / square_m)) % 2 == 0) & inside
        image = np.where(inside, np.where(dark, 30, 225), 140).astype(np.uint8)
        out = directory / f"board{i:02d}.png"
        cv2.imwrite(str(out), cv2.GaussianBlur(image, (3, 3), 0))
        paths.append(out)
    return paths


def floor_board(scene: Scene, path: Path, *, square_m: float = 0.08,
                pattern: tuple[int, int] = (9, 6)) -> Path:
    """The camera's image of a checkerboard lying on the floor, centred in the arena (PNG)."""
    cols, rows = pattern
    s = scene.oversample
    sub = (np.arange(scene.size_px * s) + 0.5) / s - 0.5
    u, v = np.meshgrid(sub, sub)
    x, y = _floor_of_pixels(scene, u, v)
    bx = x + (cols + 1) / 2 * square_m - square_m
    by = y + (rows + 1) / 2 * square_m - square_m
    inside = (bx > -square_m) & (bx < cols * square_m) & (by > -square_m) & (
        by < rows * square_m)
    dark = ((np.floor(bx / square_m) + np.floor(by / square_m)) % 2 == 0) & inside
    margin = (bx > -2 * square_m) & (bx < (cols + 1) * square_m) & (by > -2 * square_m) & (
        by < (rows + 1) * square_m)
    grey = np.where(dark, 30.0, np.where(margin, 225.0, 140.0))
    image = cv2.resize(grey.astype(np.float32), (scene.size_px, scene.size_px),
                       interpolation=cv2.INTER_AREA)
    cv2.imwrite(str(path), np.clip(np.round(image), 0, 255).astype(np.uint8))
    return path


def variant(base: Scene, **changes: object) -> Scene:
    """``base`` with some fields changed (one condition at a time)."""
    return replace(base, **changes)
