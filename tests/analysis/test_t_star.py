"""t* from the ballistic speed of the centre of mass, checked on an active Brownian particle
simulated here with numpy (speed v, translational diffusion D, rotational time τ_r all known).
The fit 4DΔ + v²Δ² reads v 6–10 % low there (with τ_r = 20 the rotation already bends the MSD
at the fitted lags) and moves by 5 % between frames every 0.1 and every 2; the path length over
consecutive frames, the old estimate, moves by a factor of three."""

import numpy as np
import pytest
from filament_lab_analysis.spatial import CentreOfMassSpeed

V, DIFF, TAU_R, DT = 0.25, 0.025, 20.0, 0.01


def _abp(seed=0, steps=400_000):
    rng = np.random.default_rng(seed)
    theta = np.cumsum(np.sqrt(2 * DT / TAU_R) * rng.standard_normal(steps))
    step = V * DT * np.column_stack([np.cos(theta), np.sin(theta)])
    step += np.sqrt(2 * DIFF * DT) * rng.standard_normal((steps, 2))
    return np.arange(steps) * DT, np.cumsum(step, axis=0)


def _estimate(t, xy, every):
    speed = CentreOfMassSpeed()
    for k in range(0, len(t), every):
        speed.push(t[k], xy[k][None, :])
    return speed


def test_the_ballistic_speed_does_not_depend_on_the_frame_interval():
    t, xy = _abp()
    found = {every: _estimate(t, xy, every) for every in (10, 50, 100, 200)}  # 0.1 … 2
    for every, speed in found.items():
        assert speed.resolved, every
        assert speed.speed_m_s == pytest.approx(V, rel=0.12), every
        assert speed.t_star_s(50.0) == pytest.approx(50.0 / speed.speed_m_s, rel=1e-12)
    speeds = [s.speed_m_s for s in found.values()]
    assert max(speeds) / min(speeds) < 1.06
    paths = [s.path_speed_m_s for s in found.values()]
    assert max(paths) / min(paths) > 3  # what the path length did


def test_sparse_frames_are_flagged_and_a_still_filament_has_no_t_star():
    t, xy = _abp(seed=1)
    sparse = _estimate(t, xy, 4000)  # every 40 = 2 τ_r: no ballistic regime left to see
    assert not sparse.resolved and sparse.speed_m_s < 0.8 * V
    still = CentreOfMassSpeed()
    for k in range(5):
        still.push(float(k), np.zeros((3, 2)))
    assert still.speed_m_s is None and still.t_star_s(1.0) is None
    glide = CentreOfMassSpeed()  # exact: uniform motion, MSD = v²Δ²
    for k in range(20):
        glide.push(0.1 * k, np.array([[0.01 * k, 0.0]]))
    assert glide.speed_m_s == pytest.approx(0.1, rel=1e-9)
