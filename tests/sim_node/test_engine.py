"""Physics of the Brownian-dynamics engine (issue 3): exact results, not plumbing."""

from pathlib import Path

import numpy as np
import pytest
from filament_lab_sim import engine, topology
from filament_lab_sim.model import SimParams
from filament_lab_sim.run import Simulation, SimulationError
from scipy import integrate
from support import engine_forces, numeric_gradient, place


def _sim(**kw):
    filament = kw.pop("filament", None)
    return Simulation(SimParams(**kw), filament=filament)




def _energy(sim, pos):
    return engine.total_energy(pos, sim.sig, sim.static, sim.static_sig, sim.excl_start,
                               sim.excl, sim.bonds, sim.params.k_bond, sim.triplets, sim.kappa,
                               sim.psi0)


@pytest.mark.parametrize("term", [0, 1, 2])
def test_forces_are_minus_the_energy_gradient(term):
    """WCA (0), bonds (1) and bending (2, with a pre-curved ψ₀) against central differences."""
    filament = topology.scoop(6, kappa=2.3, f_p=0.0, curvature_rad=0.4)
    sim = _sim(n_beads=6, n_tracers=0, arena_diameter=12, n_reinjectors=3, f_p=0.0,
               filament=filament)
    rng = np.random.default_rng(term)
    pos = np.column_stack([np.arange(6) * 0.95, 0.3 * np.sin(np.arange(6))]) - [2.4, 0]
    pos += rng.normal(0, 0.02, pos.shape)
    pos[5] = [5.3, 0.2]  # within WCA reach of the wall at radius 6, its bond stretched
    place(sim, pos)
    k_bond, kappa = sim.params.k_bond, sim.kappa.copy()
    sim.params.k_bond, sim.kappa[:] = 0.0, 0.0
    wca = engine_forces(sim)
    if term == 1:
        sim.params.k_bond = k_bond
    if term == 2:
        sim.kappa[:] = kappa
    force = engine_forces(sim) - wca if term else wca
    numeric = -numeric_gradient(lambda p: _energy(sim, p)[term], pos)
    assert np.abs(numeric).max() > 1.0, "the configuration must exercise this term"
    assert np.allclose(force, numeric, rtol=1e-5, atol=1e-5 * np.abs(numeric).max())


def test_active_force_of_a_straight_chain_is_f_p_along_it():
    sim = _sim(n_beads=5, n_tracers=0, arena_diameter=20, n_reinjectors=0, kappa=0.0, f_p=0.7)
    place(sim, np.column_stack([np.arange(5.0) - 2, np.zeros(5)]))
    sim.params.k_bond = 0.0
    force = engine_forces(sim)
    assert np.allclose(force, [[0.7, 0.0]] * 5)


def _exact_cos(kappa):
    """⟨cos ψ⟩ under exp(−κψ²/2 − U_WCA(r₁₃)): the ends of a trimer repel once |ψ| ≳ 1.95.

    Bonds are taken rigid (k_b = 4000 kT/σ² holds them to about 1.6 % of σ).
    """
    def weight(psi):
        r13 = 2 * abs(np.cos(psi / 2))
        wca = 4 * (r13**-12 - r13**-6) + 1 if r13 < engine.WCA_CUT else 0.0
        return np.exp(-kappa * psi**2 / 2 - wca)

    num = integrate.quad(lambda p: np.cos(p) * weight(p), -np.pi, np.pi, limit=200)[0]
    return num / integrate.quad(weight, -np.pi, np.pi, limit=200)[0]


@pytest.mark.parametrize("kappa", [2.0, 5.0])
def test_passive_bond_angles_follow_boltzmann(kappa):
    """64 passive trimers at kT = 1: ⟨cos(π − θ)⟩ equals the Boltzmann integral within 0.01.

    (At κ = 1 the chain folds into the steep WCA contact of beads i and i+2, where dt = 1e-4
    leaves a time-step bias; see docs/engine.md.) ``pytest -s`` prints both numbers.
    """
    trimers = topology.many(topology.linear(3, kappa=kappa, f_p=0.0), 64)
    sim = _sim(n_beads=3, n_tracers=0, arena_diameter=120, n_reinjectors=0, f_p=0.0,
               kappa=kappa, filament=trimers)
    sim.run(20_000)  # equilibrate (a trimer relaxes in ~0.1 τ̃)
    samples = []
    for _ in range(300):
        sim.run(2_000)
        p = sim.pos[: 3 * 64].reshape(64, 3, 2)
        u, v = p[:, 1] - p[:, 0], p[:, 2] - p[:, 1]
        samples.append(np.cos(np.arctan2(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0],
                                         (u * v).sum(axis=1))))
    measured = np.mean(samples)
    print(f"κ = {kappa:g}: ⟨cos(π − θ)⟩ = {measured:.4f}, exact {_exact_cos(kappa):.4f}")
    assert measured == pytest.approx(_exact_cos(kappa), abs=0.01)


def test_free_active_chain_glides_at_f_p_over_gamma():
    straight = dict(n_beads=10, n_tracers=0, arena_diameter=300, n_reinjectors=0, kappa=50.0)
    sim = _sim(**straight, kT=0.0)
    start = sim.pos[:10].mean(axis=0)
    sim.run(100_000)  # 10 τ̃
    assert np.hypot(*(sim.pos[:10].mean(axis=0) - start)) / 10.0 == pytest.approx(1.0, rel=1e-3)
    # With noise: eight stiff chains, the drift along each one's axis averages to f_p/γ.
    chains = topology.many(topology.linear(10, kappa=50.0), 8)
    sim = _sim(**straight, filament=chains)
    drift = []
    for _ in range(20):
        p0 = sim.pos[:80].reshape(8, 10, 2).copy()
        sim.run(5_000)
        p1 = sim.pos[:80].reshape(8, 10, 2)
        axis = p0[:, -1] - p0[:, 0]
        axis /= np.linalg.norm(axis, axis=1)[:, None]
        drift.append(((p1.mean(1) - p0.mean(1)) * axis).sum(1) / 0.5)
    assert np.mean(drift) == pytest.approx(1.0, rel=0.05)


def test_tracers_do_not_move_unless_touched():
    sim = _sim(n_beads=8, n_tracers=200, arena_diameter=40, f_p=0.0)
    before, beads = sim.tracers, sim.beads
    far = np.hypot(*(before[:, None] - beads[None]).transpose(2, 0, 1)).min(axis=1) > 4.0
    sim.run(20_000)  # 2 τ̃: the passive chain diffuses well under 4 σ
    assert far.sum() > 150
    assert np.array_equal(sim.tracers[far], before[far])  # athermal, untouched: bit for bit
    pusher = _sim(n_beads=8, n_tracers=1, arena_diameter=40, n_reinjectors=0, kT=0.0,
                  kappa=50.0)
    line = np.column_stack([np.arange(8.0) - 10, np.zeros(8)])
    place(pusher, np.vstack([line, [[0.0, 0.0]]]))
    pusher.run(60_000)
    assert pusher.tracers[0, 0] > 1.0  # pushed ahead of the head


def test_sleeping_tracers_change_no_bit(tmp_path):
    """Skipping the tracers whose neighbourhood has not moved (the engine's live set) gives the
    trajectory of a full force sweep at every step, bit for bit. ``run(1)`` makes every tracer
    live at each step, so it is that full sweep."""
    sim = _sim(n_beads=12, n_tracers=400, arena_diameter=26, seed=5)
    sim.run(40_000)
    sim.checkpoint(tmp_path / "ck.npz")
    full = Simulation.resume(tmp_path / "ck.npz")
    before = sim.tracers
    sim.run(10_000)
    assert sim.lists[3].counts[engine.LIVE] < 0.25 * 400  # most tracers slept
    for _ in range(10_000):
        full.run(1)
    moved = np.any(sim.tracers != before, axis=1)
    assert moved.sum() > 20  # tracers were pushed and collided meanwhile
    assert np.array_equal(sim.pos, full.pos)


def test_list_rebuilds_at_the_paper_preset():
    """docs/engine.md's rates: the beads' list is rebuilt every few tens of steps (the bead
    noise), the tracers' list every few thousand (only pushed tracers move); printed with -s."""
    from filament_lab_sim.presets import preset

    sim = Simulation(preset("paper"))
    sim.run(2_000)
    sim.stats[:] = 0
    sim.run(100_000)
    per_bead, per_tracer = 100_000 / sim.stats[0], 100_000 / max(sim.stats[1], 1)
    print(f"paper preset, 100 000 steps: a beads' list build every {per_bead:.0f} steps, a "
          f"tracers' list build every {per_tracer:.0f}")
    assert 10 < per_bead < 40 and 1_000 < per_tracer < 20_000, sim.stats


def test_reinjectors_deflect_the_filament():
    """Without re-injectors an active chain spends long stretches glued to the wall."""
    glued = {}
    for n_inj in (0, 12):
        fractions = []
        for seed in (0, 1):
            sim = _sim(n_beads=8, n_tracers=0, arena_diameter=30, n_reinjectors=n_inj,
                       kappa=30.0, seed=seed)
            radii = []
            for _ in range(300):
                sim.run(5_000)
                radii.append(np.hypot(*sim.pos[:8].mean(axis=0)))
            fractions.append(np.mean(np.array(radii[40:]) > 15 - 2.5))
        glued[n_inj] = fractions
    print(f"time within 2.5 σ of the wall, seeds 0 and 1: {glued[0][0]:.2f}, {glued[0][1]:.2f} "
          f"without re-injectors, {glued[12][0]:.2f}, {glued[12][1]:.2f} with 12")
    assert np.mean(glued[12]) < 0.5 * np.mean(glued[0])


def test_same_seed_same_trajectory_and_resume(tmp_path):
    params = dict(n_beads=12, n_tracers=150, arena_diameter=30, seed=3)
    a, b = _sim(**params), _sim(**params)
    a.run(30_000)
    b.run(10_000)
    b.checkpoint(tmp_path / "ck.npz")
    c = Simulation.resume(tmp_path / "ck.npz")
    c.run(20_000)
    assert np.array_equal(a.pos, c.pos) and c.step == a.step
    b.run(20_000)
    assert np.array_equal(a.pos, b.pos)
    assert not np.array_equal(a.pos, _sim(**{**params, "seed": 4}).pos)


def test_guards_name_the_step_and_particle():
    sim = _sim(n_beads=5, n_tracers=10, arena_diameter=20)
    pos = sim.pos.copy()
    pos[5] = pos[2] + [0.05, 0.0]  # a tracer inside a bead
    place(sim, pos)
    with pytest.raises(SimulationError, match=r"step 0 .*(tracer 0|bead 2).*blown-up overlap"):
        sim.run(10)
    sim = _sim(n_beads=5, n_tracers=10, arena_diameter=20)
    sim.pos[7] = np.nan
    with pytest.raises(SimulationError, match="tracer 2.*NaN"):
        sim.run(10)
    sim = _sim(n_beads=5, n_tracers=10, arena_diameter=20)
    sim.pos[8] = [12.0, 0.0]
    with pytest.raises(SimulationError, match="tracer 3.*left the arena"):
        sim.run(10)


def test_guards_inside_the_loop_stop_at_the_step_of_the_fault():
    """The checks before the loop pass (positions finite and inside); the fault arises during
    the steps, and the in-loop guard (engine.advance) names the step and the particle."""
    sim = _sim(n_beads=5, n_tracers=10, arena_diameter=20, seed=2)
    sim.run(100)
    sim.psi0[1] = np.nan  # the bending force of triplet 1 turns NaN at the next step
    with pytest.raises(SimulationError, match=r"step 100 .*bead [0-4].*NaN"):
        sim.run(50)
    sim = _sim(n_beads=5, n_tracers=0, arena_diameter=20, seed=2)
    r = np.hypot(*sim.pos.T)
    # Just outside the farthest bead: thermal steps (≈ 0.014 σ) carry one past within a few.
    sim.wall_r2 = (r.max() + 1e-4) ** 2
    with pytest.raises(SimulationError, match=r"step \d+ .*bead [0-4].*left the arena") as err:
        sim.run(10_000)
    assert sim.step < 10_000 and f"step {sim.step} " in str(err.value)


def test_initial_state_does_not_overlap():
    sim = _sim(n_tracers=600, seed=11)
    everything = np.vstack([sim.pos, sim.static])
    sig = np.concatenate([sim.sig, sim.static_sig])
    d = np.hypot(*(sim.pos[:, None] - everything[None]).transpose(2, 0, 1))
    reach = engine.WCA_CUT * 0.5 * (sim.sig[:, None] + sig[None])
    np.fill_diagonal(d[:, : len(sim.pos)], np.inf)
    bonded = np.zeros_like(d, dtype=bool)
    for i, j in sim.bonds:
        bonded[i, j] = bonded[j, i] = True
    assert np.all((d >= reach * 0.999) | bonded)
    assert np.all(np.hypot(*sim.tracers.T) < 25 - 0.5)


def test_default_preset_collects_tracers():
    """The paper preset (N = 37, N_t = 600, κ = 1): ⟨s⟩ grows over 300 τ̃.

    The whole curve is ``bench/bench_collection.py``: ⟨s⟩ goes 1.04 → 2.2 by 2 500 τ̃, rises
    fastest between 2 500 and 5 000 τ̃ and levels off at about 16 from 10 000 τ̃ on (fit
    s_L = 17.2, τ = 6 640 τ̃ = 29 t*).
    """
    from filament_lab_analysis.clusters import Clusters

    sim = Simulation(SimParams(seed=0))
    clusters = Clusters(sim.params.tracer_diameter)
    sizes = [clusters.compute(sim.tracers).mean_size]
    for _ in range(6):
        sim.run(500_000)
        sizes.append(clusters.compute(sim.tracers).mean_size)
    assert sizes[-1] > 1.15 * sizes[0]
    assert np.mean(sizes[4:]) > np.mean(sizes[1:3])


def test_default_preset_plateau_holds():
    """From the paper preset's state at 20 000 τ̃ (``data/``, regenerated by the script beside
    it), 250 τ̃ more: nothing crosses the wall or presses through its beads, and ⟨s⟩ stays
    within 15 % of the plateau's.

    This is a test of the wall and of a long continuation from a dense state, not of activity:
    on the plateau the clusters sit against the wall and the filament rarely reaches them.
    Measured over these 250 τ̃: ⟨s⟩ changes by less than 0.1 %, 0.8 % of the tracers move by more
    than 0.5 σ, and with f_p = 0 the same holds (⟨s⟩ within 2.6 %). Activity is tested by
    ``test_free_active_chain_glides_at_f_p_over_gamma``, the active-force tests of
    ``test_forces.py`` and ``test_default_preset_collects_tracers`` (which fails with f_p = 0).
    """
    from filament_lab_analysis.clusters import Clusters

    sim = Simulation.resume(Path(__file__).parent / "data" / "steady_paper_20000.npz")
    assert sim.params.kappa == 1.0 and sim.time == pytest.approx(20_000)
    clusters = Clusters(sim.params.tracer_diameter)
    start = clusters.compute(sim.tracers).mean_size
    fresh = clusters.compute(Simulation(SimParams(seed=0)).tracers).mean_size
    assert start > 10 * fresh, "the stored state is not a plateau state; regenerate data/"
    sizes, inset = [], []
    for _ in range(10):
        sim.run(250_000)
        sizes.append(clusters.compute(sim.tracers).mean_size)
        r = np.hypot(*sim.pos.T)
        inset.append((25 - r[sim.n_beads:].max(), 25 - r[:sim.n_beads].max()))
    assert np.all(np.abs(np.array(sizes) / start - 1) < 0.15)
    # Nothing crosses the wall, or even presses through its beads (0.5 σ apart on a circle of
    # 25 σ): at contact a tracer's centre sits ≥ 0.71 σ inside it, a bead's ≥ 0.97 σ (in the
    # checkpoint: 0.81 and 1.09).
    assert np.all(np.min(inset, axis=0) > [0.65, 0.85])
