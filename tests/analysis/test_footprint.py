import numpy as np
import pytest
from analysis.footprint import SweepWidth, inscribed_diameter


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
