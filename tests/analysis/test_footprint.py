import numpy as np
import pytest
from filament_lab_analysis.footprint import SweepWidth, inscribed_diameter


def test_inscribed_diameter_of_a_disc():
    y, x = np.mgrid[-50:51, -50:51]
    disc = (x**2 + y**2 <= 30**2)  # pixel centres within R = 30 px: diameter 6.0
    assert inscribed_diameter(disc, 0.1) == pytest.approx(6.0, abs=0.1)
    assert inscribed_diameter(np.zeros((5, 5), bool), 1.0) == 0.0


def _rod(n, b, centre):
    return centre + np.column_stack([(np.arange(n)[::-1] - (n - 1) / 2) * b, np.zeros(n)])


@pytest.mark.parametrize("offset", [0.0, 0.013, 0.031])
def test_straight_band(offset):
    d, n, b = 0.05, 10, 0.05
    lc = (n - 1) * b
    sw = SweepWidth(d, lc, 1.0)
    for k in range(400):
        sw.push(_rod(n, b, np.array([-0.8 + 0.004 * k, offset])))
    assert len(sw.widths_m) >= 3
    assert sw.median_m == pytest.approx(d, abs=sw.pixel_m)
    assert all(abs(w - d) <= sw.pixel_m for w in sw.widths_m)


@pytest.mark.parametrize("amplitude", [0.05, 0.12])
def test_snake_of_known_amplitude(amplitude):
    """A sinusoidal chain translating rigidly along x sweeps |y| ≤ A + d/2: W = 2A + d."""
    d, wavelength = 0.03, 0.4
    x = np.linspace(0, 0.8, 161)[::-1]
    shape = np.column_stack([x - 0.4, amplitude * np.sin(2 * np.pi * x / wavelength)])
    arc = np.hypot(*np.diff(shape, axis=0).T).sum()
    sw = SweepWidth(d, arc, 1.5)
    for k in range(0, 1400):
        sw.push(shape + [-0.6 + 0.002 * k, 0.0])
    assert len(sw.widths_m) >= 1
    assert sw.median_m == pytest.approx(2 * amplitude + d, abs=2 * sw.pixel_m)


def test_a_filament_that_never_moves_has_no_W():
    sw = SweepWidth(0.05, 0.45, 1.0)
    for _ in range(50):
        sw.push(_rod(10, 0.05, np.zeros(2)))
    assert sw.median_m is None and list(sw.widths_m) == []
    assert sw.footprint().any()


def test_opencv_transform_agrees_with_scipy():
    from scipy import ndimage

    rng = np.random.default_rng(2)
    mask = ndimage.binary_dilation(rng.uniform(size=(120, 150)) > 0.97, iterations=6)
    expected = 2 * (ndimage.distance_transform_edt(np.pad(mask, 1)).max() - 0.25) * 0.01
    # abs 1e-7 m = 5e-6 px: OpenCV's float32 transform (bench_footprint.py: ≤ 1.6e-6 px apart)
    assert inscribed_diameter(mask, 0.01) == pytest.approx(expected, abs=1e-7)


def test_the_raster_is_bounded_for_a_huge_arena():
    """An arena of 10⁵ filament widths (a corrupted or mistyped /arena) would need a raster of
    1.6 M × 1.6 M pixels: the pixel grows instead, so memory stays within 16 MB."""
    sw = SweepWidth(0.01, 0.1, 1000.0)
    assert max(sw.footprint().shape) <= 4098
    assert sw.pixel_m == pytest.approx(2 * 1000.01 / 4096)



def test_a_bead_past_any_number_of_pixels_is_clipped_not_looped_over():
    """A corrupted bag put one bead at y = 2.7e154 m (the fuzz corpus): the raster's row index
    overflowed int64 and reprocess ran for ever. Far, infinite and NaN ends now return at
    once; the rest of the chain is drawn as without them, and the NaN end adds nothing."""
    inner = np.array([[0.2, 0.0], [0.1, 0.0]])
    alone = SweepWidth(0.01, 10.0, 0.5)
    alone.push(inner)
    for far in ([8e-305, 2.7e154], [0.2, np.inf], [np.nan, 0.3], [-1e300, -1e300]):
        sw = SweepWidth(0.01, 10.0, 0.5)
        sw.push(np.array([far, *inner]))
        assert (sw.footprint() >= alone.footprint()).all(), far
        if np.isnan(far).any():
            assert (sw.footprint() == alone.footprint()).all()


# --- the raster itself, against a brute-force one ------------------------------------------

def _brute_raster(beads, x0, y0, pixel, radius, shape):
    """Every pixel centre within ``radius`` of the polyline (or of the one bead), by the
    point–segment distance of each centre to each segment: no intervals, no rows. Also the
    pixels too close to the boundary to call (|distance − radius| < 1e-9 m)."""
    ny, nx = shape
    cx = x0 + (np.arange(nx) + 0.5) * pixel
    cy = y0 + (np.arange(ny) + 0.5) * pixel
    px, py = np.meshgrid(cx, cy)
    dist = np.full(shape, np.inf)
    ends = zip(beads[:-1], beads[1:]) if len(beads) > 1 else [(beads[0], beads[0])]
    for a, b in ends:
        e = b - a
        t = np.clip(((px - a[0]) * e[0] + (py - a[1]) * e[1]) / max(e @ e, 1e-300), 0, 1)
        dist = np.minimum(dist, np.hypot(px - a[0] - t * e[0], py - a[1] - t * e[1]))
    return dist <= radius, np.abs(dist - radius) < 1e-9


def _chains():
    rng = np.random.default_rng(7)
    yield "one bead", np.array([[0.31, -0.17]])
    yield "two beads", np.array([[-0.4, 0.1], [0.35, 0.42]])
    yield "horizontal", np.array([[-0.5, 0.123], [0.5, 0.123]])
    yield "vertical", np.array([[0.2, -0.6], [0.2, 0.5]])
    yield "coincident beads", np.array([[0.1, 0.1], [0.1, 0.1], [0.3, 0.05]])
    yield "off the grid", np.array([[-1.3, 0.2], [-0.7, 0.25], [-0.6, 1.4]])
    # The grid's edges (GRIDS["metres"], 90 × 130 pixels of 0.0123 m from (-0.83, -0.61)):
    # capsules that reach only the last row, the first row, the last column, the first column
    # (their centre line 0.8 r beyond it), lines across all four edges, a bead 1e150 m out
    # and a segment wholly that far (the clamp before int(): a float past int64 is anything).
    r = 0.047
    yield "grazing the last row", np.array([[-0.5, 0.49085 + 0.8 * r], [0.5, 0.49085 + 0.8 * r]])
    yield "grazing the first row", np.array([[-0.5, -0.60385 - 0.8 * r],
                                             [0.5, -0.60385 - 0.8 * r]])
    yield "grazing the last column", np.array([[0.76285 + 0.8 * r, -0.4],
                                               [0.76285 + 0.8 * r, 0.3]])
    yield "grazing the first column", np.array([[-0.82385 - 0.8 * r, -0.4],
                                                [-0.82385 - 0.8 * r, 0.3]])
    yield "across every edge", np.array([[-3.0, -0.2], [3.0, 0.1], [0.05, 3.0], [0.1, -3.0]])
    yield "a bead far out", np.array([[0.1, 0.1], [0.2, 1e150]])
    yield "wholly far out", np.array([[5.0, 1e150], [6.0, 3e150], [-1e150, -1e150]])
    for k in range(6):
        steps = rng.normal(0, 0.08, (int(rng.integers(3, 30)), 2))
        yield f"random walk {k}", rng.uniform(-0.4, 0.4, 2) + np.cumsum(steps, axis=0)


#: Grids: metres with the origin below and left of the arena (as SweepWidth lays it out), and
#: pixel-sized units with the origin up and to the right (a pixel above one unit, an origin
#: above zero: arithmetic that is right only for the first passed with it alone).
GRIDS = {"metres": (-0.83, -0.61, 0.0123), "pixel units": (310.0, 1450.0, 1.7)}


@pytest.mark.parametrize("grid_units", GRIDS)
@pytest.mark.parametrize(("name", "beads"), list(_chains()), ids=[n for n, _ in _chains()])
def test_raster_is_every_pixel_centre_within_the_radius(name, beads, grid_units):
    """The capsule-interval raster against the brute-force distance of every pixel centre,
    on an offset grid with non-square extent; its bounding box is that of the set pixels."""
    from filament_lab_analysis.footprint import _rasterise

    shape, radius = (90, 130), 0.047
    x0, y0, pixel = GRIDS[grid_units]
    scale = pixel / GRIDS["metres"][2]  # the same picture on the other grid
    beads = (beads - GRIDS["metres"][:2]) * scale + (x0, y0)
    radius *= scale
    grid = np.zeros(shape, np.uint8)
    bbox = np.array([shape[1], -1, shape[0], -1], np.int64)
    _rasterise(grid, np.ascontiguousarray(beads, np.float64), x0, y0, pixel, radius, bbox)
    inside, tie = _brute_raster(beads, x0, y0, pixel, radius, shape)
    wrong = (grid.astype(bool) != inside) & ~tie
    assert not wrong.any(), (name, np.argwhere(wrong)[:5], int(inside.sum()), int(grid.sum()))
    rows, cols = np.nonzero(grid)
    if len(rows):
        assert list(bbox) == [cols.min(), cols.max(), rows.min(), rows.max()], name
    else:
        assert list(bbox) == [shape[1], -1, shape[0], -1], name
    # A second chain adds to the grid and the box, never clears them.
    more = (np.array([[0.6, -0.5], [0.7, -0.45]]) - GRIDS["metres"][:2]) * scale + (x0, y0)
    _rasterise(grid, more, x0, y0, pixel, radius, bbox)
    inside2, tie2 = _brute_raster(more, x0, y0, pixel, radius, shape)
    assert not ((grid.astype(bool) != (inside | inside2)) & ~(tie | tie2)).any(), name
    rows, cols = np.nonzero(grid)
    assert list(bbox) == [cols.min(), cols.max(), rows.min(), rows.max()], name


@pytest.mark.parametrize("width_px", [1, 2, 3, 4, 5, 8])
def test_inscribed_diameter_of_a_band_is_exact(width_px):
    """A band n pixels wide: the transform peaks at n/2 (n even) or (n + 1)/2 (n odd), so the
    diameter is n − ½ or n + ½ pixels, exactly; the band may touch the image edge."""
    mask = np.zeros((40, 60), bool)
    mask[10 : 10 + width_px, :] = True
    want = width_px + (0.5 if width_px % 2 else -0.5)
    assert inscribed_diameter(mask, 0.02) == pytest.approx(want * 0.02, abs=1e-6)
    assert inscribed_diameter(mask.T.copy(), 1.0) == pytest.approx(want, abs=1e-5)


def test_windows_close_after_one_contour_length_of_travel():
    """A rod stepping 1/8 of ℓ_c per frame (its centre given, so the travel is exact in
    binary): a window closes at every 8th step, then starts from the frame that closed it; a
    centre of mass that does not move closes none; an empty frame is skipped."""
    d, n, b = 0.05, 10, 0.05
    lc = 1.0
    sw = SweepWidth(d, lc, 3.0)
    assert sw.pixel_m == d / 16

    def push(k):
        centre = np.array([-1.5 + 0.125 * k, 0.0])
        sw.push(_rod(n, b, centre), com_m=centre)

    for k in range(8):
        push(k)
    assert sw.n_windows == 0
    push(8)
    assert sw.n_windows == 1
    start = sw.footprint()
    # The new window holds only the frame that closed the last one: a rod of length 9 b + d.
    assert start.any(axis=0).sum() * sw.pixel_m == pytest.approx(9 * b + d, abs=2 * sw.pixel_m)
    for k in range(9, 41):
        push(k)
        sw.push(np.zeros((0, 2)))
    assert sw.n_windows == 5 and len(sw.widths_m) == 5
    assert all(abs(w - d) <= sw.pixel_m for w in sw.widths_m)
    # Without com_m the centre is the beads' mean: the same windows, to rounding.
    free = SweepWidth(d, lc, 3.0)
    for k in range(41):
        free.push(_rod(n, b, np.array([-1.5 + 0.125 * k + 1e-9 * k, 0.0])))
    assert free.n_windows == 5
    still = SweepWidth(d, lc, 3.0)
    for k in range(40):
        still.push(_rod(n, b, np.array([-1.5 + 0.125 * k, 0.0])), com_m=np.zeros(2))
    assert still.n_windows == 0 and still.median_m is None


def _back_and_forth(k: int) -> float:
    """x (m) of a chain stepping 2 mm per frame between −1 and 0.6 m and back."""
    phase = k % 1600
    return -1.0 + 0.002 * (phase if phase < 800 else 1600 - phase)


def test_max_windows_keeps_the_latest_widths():
    """Two straight windows, then windows of a snake of known width: with max_windows = 2 the
    median is the snake's, with None it is the middle of all windows."""
    d, amplitude = 0.03, 0.1
    x = np.linspace(0, 0.8, 161)[::-1]
    snake = np.column_stack([x - 0.4, amplitude * np.sin(2 * np.pi * x / 0.4)])
    rod = np.column_stack([x - 0.4, np.zeros_like(x)])
    arc = np.hypot(*np.diff(snake, axis=0).T).sum()
    runs = {}
    for keep in (2, None):
        sw = SweepWidth(d, arc, 2.0, max_windows=keep)
        straight = int(2.05 * arc / 0.002)
        for k in range(straight):
            sw.push(rod + [_back_and_forth(k), 0.0])
        assert sw.n_windows == 2
        for k in range(straight, straight + int(3.0 * arc / 0.002)):
            sw.push(snake + [_back_and_forth(k), 0.0])
        assert sw.n_windows == 5
        runs[keep] = sw
    assert len(runs[2].widths_m) == 2 and len(runs[None].widths_m) == 5
    assert runs[2].median_m == pytest.approx(2 * amplitude + d, abs=2 * runs[2].pixel_m)
    every = list(runs[None].widths_m)
    assert every[:2] == pytest.approx([d, d], abs=runs[2].pixel_m)
    assert every[2:] == pytest.approx([2 * amplitude + d] * 3, abs=2 * runs[2].pixel_m)
    assert list(runs[2].widths_m) == every[3:]
    # The median of [d, d, W, W, W] is W; the mean would be 0.6 W + 0.4 d.
    assert runs[None].median_m == sorted(every)[2]
    assert eval(repr(runs[2])).max_windows == 2  # the repr is eval-able


@pytest.mark.parametrize("direction", [(1.0, 0.0), (0.0, 1.0), (-0.6, -0.8)])
def test_each_window_is_the_inscribed_circle_of_its_frames(direction):
    """Every window's W equals the inscribed diameter of the brute-force raster of exactly the
    frames it holds (the one that closes a window starts the next), for a snake moving along
    x, along y and diagonally back towards the extent's lower left corner, where the raster's
    origin is: no window loses or gains a row, a column or a frame."""
    d, extent = 0.05, 1.0
    x = np.linspace(0, 0.3, 21)
    snake = np.column_stack([x - 0.15, 0.04 * np.sin(2 * np.pi * x / 0.15)])
    u = np.array(direction) / np.hypot(*direction)
    shape = snake @ np.array([[u[0], u[1]], [-u[1], u[0]]])  # the snake turned along u
    arc = float(np.hypot(*np.diff(snake, axis=0).T).sum())
    sw = SweepWidth(d, arc, extent)
    n = sw.footprint().shape[0]
    start = -0.8 * u  # to 0.8 u: the first or last frames within a width of the extent's edge
    frames, closed_at = [], []
    for k in range(201):
        beads = shape + start + u * 0.008 * k
        frames.append(beads)
        before = sw.n_windows
        sw.push(beads)
        if sw.n_windows > before:
            closed_at.append(k)
    assert len(closed_at) >= 2

    def brute(held):  # brute force over each frame's own box of pixels
        mask = np.zeros((n, n), bool)
        for beads in held:
            lo = np.maximum(((beads.min(axis=0) - d - sw._origin) / sw.pixel_m).astype(int), 0)
            hi = np.minimum(((beads.max(axis=0) + d - sw._origin) / sw.pixel_m).astype(int), n)
            x0, y0 = sw._origin + lo * sw.pixel_m
            inside, _ = _brute_raster(beads, x0, y0, sw.pixel_m, d / 2,
                                      (hi[1] - lo[1], hi[0] - lo[0]))
            mask[lo[1]:hi[1], lo[0]:hi[0]] |= inside
        return mask

    first = 0
    for k, width in zip(closed_at, sw.widths_m):
        assert width == pytest.approx(inscribed_diameter(brute(frames[first:k + 1]),
                                                         sw.pixel_m), abs=1e-9), k
        first = k
    # The open window, pixel for pixel, with the origin at −(extent + d) − one pixel.
    assert sw._origin == pytest.approx(-(extent + d) - sw.pixel_m)
    assert (sw.footprint().astype(bool) != brute(frames[first:])).sum() <= 2


def test_a_filament_without_length_closes_no_window():
    """ℓ_c = 0 (a single bead): no window ever closes, however far it travels."""
    sw = SweepWidth(0.05, 0.0, 1.0)
    for k in range(100):
        sw.push(np.array([[-0.5 + 0.01 * k, 0.0]]))
    assert sw.n_windows == 0 and sw.median_m is None


def test_time_windows_close_after_their_interval():
    """window_s: a window closes once that much time has passed since it opened, whatever the
    travel; without the frames' times it is refused."""
    sweep = SweepWidth(0.1, 1.0, 5.0, window_s=2.0)
    chain = np.column_stack([np.linspace(0, 1, 11), np.zeros(11)])
    for k in range(21):  # frames every 0.5 s to 10 s: windows close at 2, 4, 6, 8 and 10 s
        sweep.push(chain, t_s=0.5 * k)
    assert sweep.n_windows == 5
    with pytest.raises(ValueError, match="needs each frame's time"):
        SweepWidth(0.1, 1.0, 5.0, window_s=2.0).push(chain)


@pytest.mark.parametrize("widths_across, given", [(1024, True), (1025, False)])
def test_W_is_withheld_below_four_pixels_per_width(widths_across, given):
    """A square grid of 4096 pixels over 2·(extent + width): 4 pixels per width at an arena of
    4096/4 − 2 = 1022 widths and no finer; W is given only from 4 pixels per width on."""
    width = 1.0
    extent = (widths_across / 2 - 1) * width
    sweep = SweepWidth(width, 2.0, extent)
    sweep.compute(np.array([[[x, 0.0], [x + 1, 0.0]] for x in np.linspace(0, 10, 40)]))
    assert (sweep.withheld is None) is given
    assert (sweep.median_m is not None) is given
