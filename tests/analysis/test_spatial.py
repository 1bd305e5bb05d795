import numpy as np
import pytest
from filament_lab_analysis.spatial import (
    CentreOfMassSpeed,
    centralised_radius_m,
    mean_radius,
    uniform_radius_m,
)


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


def _bounce(a=2.0, v=0.5, dt=0.01, t_end=200.0):
    """A centre of mass along a diameter, ±a at speed v (a triangle wave)."""
    t = np.arange(0.0, t_end, dt)
    phase = (t % (4 * a / v)) / (4 * a / v)
    x = np.where(phase < 0.5, -a + 4 * a * phase, 3 * a - 4 * a * phase)
    return t, np.column_stack([x, np.zeros_like(x)])


def test_passage_transits_of_a_bounce_along_a_diameter():
    """From leaving r ≥ 0.9 a to reaching it on the far side: 1.8 a / v exactly, to a frame."""
    from filament_lab_analysis.spatial import passage_t_star_s, passage_times

    t, com = _bounce()
    transits = passage_times(t, com)
    assert len(transits) == 25  # 200 s of 16 s round trips: two crossings each
    assert transits == pytest.approx(1.8 * 2.0 / 0.5, abs=0.025)  # both ends to a frame
    assert passage_t_star_s(t, com) == pytest.approx(7.2, abs=0.025)


def test_a_slide_along_the_wall_is_no_passage():
    """Round the circle r = a: always in the band, never through the disc: no transit. A
    centre of mass that goes in to 0.6 a and back out does not cross either."""
    from filament_lab_analysis.spatial import passage_t_star_s, passage_times

    t = np.arange(0.0, 100.0, 0.01)
    circle = np.column_stack([np.cos(t), np.sin(t)])
    assert len(passage_times(t, circle)) == 0 and passage_t_star_s(t, circle) is None
    r = 0.8 + 0.2 * np.cos(t)  # between 0.6 and 1.0 of r_max
    shallow = np.column_stack([r * np.cos(0.1 * t), r * np.sin(0.1 * t)])
    assert len(passage_times(t, shallow)) == 0


def test_contour_speed_of_a_gliding_chain_and_of_jitter():
    """A straight chain, head first, gliding at 3 m/s toward its head: v_∥ = 3 exactly, so
    t* = D / 3. Moving sideways it has no speed along the contour; backward, none forward."""
    from filament_lab_analysis.spatial import ContourSpeed

    chain = np.column_stack([np.arange(10)[::-1] * 1.0, np.zeros(10)])  # head at x = 9
    ahead, sideways, back = ContourSpeed(), ContourSpeed(), ContourSpeed()
    for k in range(5):
        ahead.push(0.1 * k, chain + [0.3 * k, 0.0])
        sideways.push(0.1 * k, chain + [0.0, 0.3 * k])
        back.push(0.1 * k, chain - [0.3 * k, 0.0])
    assert ahead.speed_m_s == pytest.approx(3.0) and ahead.t_star_s(6.0) == pytest.approx(2.0)
    assert sideways.speed_m_s is None and back.speed_m_s is None


def test_past_max_samples_every_other_sample_is_dropped():
    """Thinning keeps the first sample and every second one after it (the shortest lag
    doubles); dropping the oldest instead would keep 1…10."""
    speed = CentreOfMassSpeed(max_samples=10)
    for k in range(11):
        speed.push(float(k), np.array([[float(k), 0.0]]))
    assert speed._t == [0.0, 2.0, 4.0, 6.0, 8.0, 10.0]


def _circle_speed(step_rad):
    """The centre of mass on a circle at constant speed, ``step_rad`` of arc per frame: its
    MSD, 2R²(1 − cos ωΔ), has a log-log slope below 2 that falls with the lag."""
    speed = CentreOfMassSpeed()
    for k in range(400):
        angle = step_rad * k
        speed.push(float(k), np.array([[np.cos(angle), np.sin(angle)]]))
    return speed


def test_the_ballistic_regime_is_resolved_only_when_the_first_lag_is_nearly_ballistic():
    """A circle at 0.05 rad per frame is ballistic at the first lags (MSD slope 2.00):
    resolved. A persistent random walk whose velocity forgets itself within one frame has a
    slope of about 1.7 at the first lag (persistence two frames), falling after it: not
    resolved (t* biased high)."""
    fine = _circle_speed(0.05)
    assert fine.resolved and fine.speed_m_s == pytest.approx(0.05, rel=1e-3)
    rng = np.random.default_rng(1)
    velocity = np.zeros((20000, 2))
    for k in range(1, len(velocity)):
        velocity[k] = velocity[k - 1] * np.exp(-0.5) + np.sqrt(1 - np.exp(-1)) * rng.normal(0, 1, 2)
    xy = np.cumsum(velocity, axis=0)
    coarse = CentreOfMassSpeed()
    for k in range(len(xy)):
        coarse.push(float(k), xy[k][None, :])
    assert not coarse.resolved


def test_the_msd_fit_takes_the_lags_up_to_one_past_the_steepest(monkeypatch):
    """The documented rule, computed here by hand on a trajectory with a diffusive and a
    ballistic part: lags geometric up to n/10, the fit over the lags up to one past the
    steepest log-log slope in the first half, MSD/lag = 4D + v² lag by least squares."""
    rng = np.random.default_rng(4)
    t = np.arange(3000.0)
    heading = np.cumsum(rng.normal(0, 0.05, len(t)))
    xy = np.cumsum(np.column_stack([np.cos(heading), np.sin(heading)]), axis=0) \
        + rng.normal(0, 0.3, (len(t), 2))
    speed = CentreOfMassSpeed()
    for k in range(len(t)):
        speed.push(t[k], xy[k][None, :])
    lags = np.unique(np.round(np.geomspace(1, len(t) // 10, 30)).astype(int))
    msd = np.array([np.mean(np.sum((xy[k:] - xy[:-k]) ** 2, axis=1)) for k in lags])
    slope = np.gradient(np.log(msd), np.log(lags.astype(float)))
    top = int(np.argmax(slope[: len(slope) // 2]))
    use = slice(0, top + 2)
    design = np.column_stack([lags[use], lags[use] ** 2.0]) / msd[use, None]
    coef = np.linalg.lstsq(design, np.ones(top + 2), rcond=None)[0]
    assert speed.speed_m_s == pytest.approx(np.sqrt(coef[1]), rel=1e-6)


def test_mean_radius_of_five_tracers_by_hand():
    """Radii 5, 1, 2, 10 and 0: ⟨r⟩ = 3.6 (every tracer counted, not the first two)."""
    from filament_lab_analysis.spatial import mean_radius

    xy = np.array([[3.0, 4.0], [0.0, 1.0], [-2.0, 0.0], [6.0, 8.0], [0.0, 0.0]])
    assert mean_radius(xy) == pytest.approx(3.6, rel=1e-15)


def test_path_speed_by_hand():
    """The centre of mass from (0, 0) at 0 s to (3, 4) at 2 s to (3, 10) at 3 s: 11 m in
    3 s. A frame that does not move time forward is ignored."""
    from filament_lab_analysis.spatial import CentreOfMassSpeed

    speed = CentreOfMassSpeed()
    assert speed.path_speed_m_s is None
    for t, com in ((0.0, (0.0, 0.0)), (2.0, (3.0, 4.0)), (2.0, (50.0, 50.0)),
                   (3.0, (3.0, 10.0))):
        speed.push(t, np.array([com]))
    assert speed.path_speed_m_s == pytest.approx(11 / 3, rel=1e-15)
    speed.push(1.0, np.array([[0.0, 0.0]]))  # back in time: ignored
    assert speed.path_speed_m_s == pytest.approx(11 / 3, rel=1e-15)


def test_contour_speed_of_a_bent_chain_by_hand():
    """Four beads, head first, at (0, 3), (0, 2), (1, 1), (2, 1), all moved by (0, 0.5) in
    0.5 s. Their head-ward tangents: (0, 1), (−1, 2)/√5, (−2, 1)/√5 and (−1, 0); the
    projections 0.5, 1/√5, 0.5/√5 and 0 sum to 0.5 + 1.5/√5 over 4 beads × 0.5 s:
    v_∥ = 0.25 + 0.75/√5 m/s, t* = D / v_∥."""
    from filament_lab_analysis.spatial import ContourSpeed

    chain = np.array([[0.0, 3.0], [0.0, 2.0], [1.0, 1.0], [2.0, 1.0]])
    speed = ContourSpeed()
    speed.push(0.0, chain)
    assert speed.speed_m_s is None
    speed.push(0.5, chain + [0.0, 0.5])
    expected = 0.25 + 0.75 / np.sqrt(5)
    assert speed.speed_m_s == pytest.approx(expected, rel=1e-14)
    assert speed.t_star_s(2.0) == pytest.approx(2.0 / expected, rel=1e-14)
    speed.push(0.6, chain[:1])  # one bead: no tangent, and the next frame pairs with none
    speed.push(0.7, chain + [0.0, 100.0])
    assert speed.speed_m_s == pytest.approx(expected, rel=1e-14)
    backward = ContourSpeed()
    backward.push(0.0, chain)
    backward.push(1.0, chain - [0.0, 0.5])  # toward the tail: no forward speed
    assert backward.speed_m_s is None and backward.t_star_s(2.0) is None
