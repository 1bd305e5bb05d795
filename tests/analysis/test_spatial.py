import numpy as np
import pytest
from analysis.spatial import CentreOfMassSpeed, centralised_radius_m, mean_radius, uniform_radius_m


def test_mean_radius_exact():
    assert mean_radius(np.array([[3.0, 4.0], [0.0, -1.0]])) == 3.0
    assert np.isnan(mean_radius(np.zeros((0, 2))))


def test_references():
    assert uniform_radius_m(3.0) == 2.0
    assert centralised_radius_m(0.5, 36) == pytest.approx(1.0)
    rng = np.random.default_rng(0)
    r = np.sqrt(rng.uniform(0, 1, 200_000)) * 3.0  # uniform over a disc of radius 3
    assert r.mean() == pytest.approx(uniform_radius_m(3.0), rel=0.01)


def test_t_star_of_a_constant_glide():
    speed = CentreOfMassSpeed()
    for k in range(11):
        speed.push(0.5 * k, np.array([[0.2 * k, 1.0], [0.2 * k - 0.1, 1.0]]))
    assert speed.speed_m_s == pytest.approx(0.4)
    assert speed.t_star_s(2.0) == pytest.approx(5.0)
    still = CentreOfMassSpeed()
    still.push(0.0, np.zeros((2, 2)))
    still.push(1.0, np.zeros((2, 2)))
    assert still.t_star_s(1.0) is None
