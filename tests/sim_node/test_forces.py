"""The engine's forces and energy against a plain-numpy potential written here from the design
card (WCA between all pairs with σ_ij the arithmetic mean, cut at 2^(1/6) σ_ij, directly bonded
beads excluded; harmonic bonds (k_b/2)(r − 1)²; bending (κ/2)(ψ − ψ₀)²; the active force
f_p,i/deg_i along each bond of bead i), differentiated by central differences, and hand cases of
the active force on branched filaments. Fast, so mutation/run.py uses it for engine.py."""

import numpy as np
import pytest
from filament_lab_sim import engine, topology
from filament_lab_sim.model import SimParams
from filament_lab_sim.run import Simulation
from support import engine_forces, numeric_gradient, place

CUT = 2 ** (1 / 6)


def _sim(filament, **kw):
    return Simulation(SimParams(n_beads=filament.n_beads, **kw), filament=filament)




def _reference_energy(pos, sim, filament):
    """(U_WCA, U_bond, U_bend) from the design card, every pair by numpy broadcasting."""
    sig = sim.sig
    bonded = {tuple(sorted(b)) for b in filament.bonds.tolist()}
    d = pos[:, None, :] - pos[None, :, :]
    r = np.hypot(d[..., 0], d[..., 1])
    s = 0.5 * (sig[:, None] + sig[None, :])
    i, j = np.triu_indices(len(pos), 1)
    keep = np.array([(a, b) not in bonded for a, b in zip(i.tolist(), j.tolist())], dtype=bool)
    rs, ss = r[i, j][keep], s[i, j][keep]
    ds = np.hypot(*(pos[:, None, :] - sim.static[None, :, :]).transpose(2, 0, 1))
    sw = 0.5 * (sig[:, None] + sim.static_sig[None, :])
    rs, ss = np.concatenate([rs, ds.ravel()]), np.concatenate([ss, sw.ravel()])
    near = rs < CUT * ss
    x = (ss[near] / rs[near]) ** 6
    u_wca = float(np.sum(4 * (x * x - x) + 1))
    b = filament.bonds
    length = np.hypot(*(pos[b[:, 1]] - pos[b[:, 0]]).T)
    u_bond = float(np.sum(0.5 * sim.params.k_bond * (length - 1.0) ** 2))
    t = filament.triplets
    u = pos[t[:, 1]] - pos[t[:, 0]]
    v = pos[t[:, 2]] - pos[t[:, 1]]
    psi = np.arctan2(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0], np.sum(u * v, axis=1))
    u_bend = float(np.sum(0.5 * filament.kappa * (psi - filament.psi0) ** 2))
    return np.array([u_wca, u_bond, u_bend])


def _reference_active(pos, filament, n):
    """f_p,i/deg_i along each bond i → j (unit vector from i to j), on both of its beads."""
    out = np.zeros((n, 2))
    degree = np.bincount(filament.bonds.ravel(), minlength=filament.n_beads)
    for i, j in filament.bonds.tolist():
        unit = (pos[j] - pos[i]) / np.linalg.norm(pos[j] - pos[i])
        out[i] += filament.f_p[i] / degree[i] * unit
        out[j] += filament.f_p[j] / degree[j] * unit
    return out


def _crowded(filament_kw=None):
    """A pre-curved, stiff 6-bead scoop with an active force, three tracers (σ = 0.5) pressed
    against it and against each other, a bead and a tracer inside the (turned) wall's reach."""
    filament = topology.scoop(6, kappa=2.3, f_p=0.8, curvature_rad=0.4)
    sim = _sim(filament, n_tracers=3, arena_diameter=12, n_reinjectors=3, f_p=0.8)
    # The wall and re-injectors turned by 0.2 rad: a static set with no mirror line along x
    # (the engine's own are symmetric under y → −y, which would hide a sign error in y).
    cos, sin = np.cos(0.2), np.sin(0.2)
    sim.static[:] = sim.static @ np.array([[cos, sin], [-sin, cos]])
    engine.sort_static(sim.static, sim.half_box, sim.scell_head, sim.scell_next)
    rng = np.random.default_rng(7)
    beads = np.column_stack([np.arange(6) * 0.95, 0.3 * np.sin(np.arange(6))]) - [2.4, 0]
    beads += rng.normal(0, 0.02, beads.shape)
    beads[5] = 5.0 * np.array([np.cos(0.6), np.sin(0.6)])  # the wall pushes with ≈ 23
    # Two tracers on bead 0 (a row with two partners in reach) and on each other.
    tracers = np.array([[0.0 - 2.4, 0.78], [0.4 - 2.4, 0.62], [0.0, -5.3]])
    place(sim, np.vstack([beads, tracers]))
    return sim, filament


def test_energy_equals_the_design_cards_potential():
    sim, filament = _crowded()
    numba_u = engine.total_energy(sim.pos, sim.sig, sim.static, sim.static_sig, sim.excl_start,
                                  sim.excl, sim.bonds, sim.params.k_bond, sim.triplets,
                                  sim.kappa, sim.psi0)
    reference = _reference_energy(sim.pos, sim, filament)
    assert (reference > 1.0).all(), "each term must be exercised"
    assert numba_u == pytest.approx(reference, rel=1e-12)


@pytest.mark.parametrize("term", ["wca", "bond", "bend", "active"])
def test_forces_are_minus_the_gradient_plus_the_active_force(term):
    """Each term alone (the others switched off in the engine), so that a small one is not
    hidden beside a large one: WCA over bead–bead, bead–tracer, tracer–tracer and wall pairs,
    bonds, pre-curved bending, and the active force."""
    sim, filament = _crowded()
    pos = sim.pos.copy()
    saved = sim.params.k_bond, sim.kappa.copy(), sim.fp_share.copy()

    # Mixed stiffness along the chain: a κ = 0 triplet before stiff ones, and one at κ = 1.
    saved[1][:2] = (0.0, 1.0)
    filament.kappa[:2] = (0.0, 1.0)

    def switch(on: str) -> None:  # WCA is always on in the engine
        sim.params.k_bond = saved[0] if on == "bond" else 0.0
        sim.kappa[:] = saved[1] if on == "bend" else 0.0
        sim.fp_share[:] = saved[2] if on == "active" else 0.0

    switch("wca")
    wca_only = engine_forces(sim)
    switch(term)
    force = engine_forces(sim) - (0.0 if term == "wca" else wca_only)
    index = {"wca": 0, "bond": 1, "bend": 2}
    if term == "active":
        expected = _reference_active(pos, filament, len(pos))
    else:
        def energy(p):
            return _reference_energy(p, sim, filament)[index[term]]
        expected = -numeric_gradient(energy, pos, h=1e-7 if term == "wca" else 1e-6)
    scale = np.abs(expected).max()
    assert scale > 0.5, "the configuration must exercise this term"
    if term == "wca":
        assert (np.abs(expected[6:]).max(axis=1) > 1.0).all(), "every tracer must be pushed"
        # No force may dwarf the others (a 10⁷ wall force once hid every pair force inside
        # the tolerance): the largest is within 100× of the smallest non-zero one.
        rows = np.abs(expected).max(axis=1)
        assert scale < 100 * rows[rows > 1e-9].min()
    # Each particle against its own scale, so that a small force is not hidden by a large one.
    own = np.abs(expected).max(axis=1, keepdims=True)
    assert (np.abs(force - expected) <= 1e-6 * own + 1e-7 * scale).all(), np.abs(
        force - expected).max()


def _straight_starfish(arms, arm_beads, f_p=0.9, angles=None):
    filament = topology.starfish(arms, arm_beads, kappa=0.0, f_p=f_p)
    pos = np.zeros((filament.n_beads, 2))
    for a in range(arms):
        angle = 2 * np.pi * a / arms + 0.3 if angles is None else angles[a]
        for k in range(arm_beads):
            pos[1 + a * arm_beads + k] = (k + 1) * np.array([np.cos(angle), np.sin(angle)])
    return filament, pos, f_p


def test_active_force_of_a_starfish_by_hand():
    """Straight arms at 120°, bonds at rest: the hub's three pushes cancel; every arm bead is
    pushed outwards along its arm with f_p (halves from two bonds, or the tip's one bond).
    Then the arms in a T, where the hub's share of each bond shows."""
    filament, pos, f_p = _straight_starfish(3, 2)
    sim = _sim(filament, n_tracers=0, arena_diameter=20, n_reinjectors=0, f_p=f_p,
               kappa=0.0)
    place(sim, pos)
    force = engine_forces(sim)
    assert np.allclose(force[0], 0.0, atol=1e-12)
    outward = pos[1:] / np.linalg.norm(pos[1:], axis=1)[:, None]
    assert np.allclose(force[1:], f_p * outward, atol=1e-12)
    # Arms in a T (two opposite, one at right angles): the hub's three shares no longer cancel,
    # and f_p/3 along each bond leaves f_p/3 along the odd arm.
    filament, pos, f_p = _straight_starfish(3, 2, angles=(0.3, 0.3 + np.pi / 2, 0.3 + np.pi))
    place(sim, pos)
    force = engine_forces(sim)
    odd = np.array([np.cos(0.3 + np.pi / 2), np.sin(0.3 + np.pi / 2)])
    assert np.allclose(force[0], f_p / 3 * odd, atol=1e-12)
    outward = pos[1:] / np.linalg.norm(pos[1:], axis=1)[:, None]
    assert np.allclose(force[1:], f_p * outward, atol=1e-12)


def test_active_force_of_a_split_tail_by_hand():
    """A straight chain 0→1→2→3 and a branch 4→5→1 at right angles into bead 1, bonds at rest.
    Bead 1 has three bonds: f_p/3 along each of 0→1, 1→2 and 5→1; bead 4 (the branch's free
    end) f_p along 4→5."""
    filament = topology.split_tail(4, branch=2, kappa=0.0, f_p=0.6)
    pos = np.array([[0.0, 0], [1, 0], [2, 0], [3, 0], [1, -2], [1, -1]])
    sim = _sim(filament, n_tracers=0, arena_diameter=20, n_reinjectors=0, f_p=0.6, kappa=0.0)
    place(sim, pos)
    force = engine_forces(sim)
    x, y = np.array([1.0, 0]), np.array([0.0, 1])
    expected = 0.6 * np.array([x, (2 * x + y) / 3, x, x, y, y])
    assert np.allclose(force, expected, atol=1e-12)


def test_a_folded_chain_excludes_only_bonded_pairs():
    """Three beads folded to 60°: beads 0 and 2 are 1 σ apart, inside the WCA cut, and not
    bonded, so they repel (the exclusion list must hold bead 1's neighbours only)."""
    filament = topology.linear(3, kappa=0.0, f_p=0.0)
    sim = _sim(filament, n_tracers=1, arena_diameter=20, kappa=0.0, f_p=0.0)
    beads = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, np.sqrt(3) / 2]])
    place(sim, np.vstack([beads, [[6.0, 6.0]]]))
    numba_u = engine.total_energy(sim.pos, sim.sig, sim.static, sim.static_sig, sim.excl_start,
                                  sim.excl, sim.bonds, sim.params.k_bond, sim.triplets,
                                  sim.kappa, sim.psi0)
    assert numba_u[0] == pytest.approx(1.0, rel=1e-12)  # 4(1 − 1) + 1 at r = σ: one pair
    assert numba_u == pytest.approx(_reference_energy(sim.pos, sim, filament), rel=1e-12)


def test_a_partial_sweep_equals_a_full_one():
    """After a step in which one far tracer moved, only the tracers near it (and near the
    beads) are live; their forces and the beads' must equal a full sweep at the new positions,
    bit for bit (the others are not due: they do not move). Three far tracers in a row,
    0.45 σ apart, are the first tracers: the end one (8) moves, so its neighbour (7) is live
    and the other end (6) is not, though its row holds the pair that pushes 7."""
    sim, _ = _crowded()
    far = np.array([[3.0, -3.0], [3.45, -3.0], [3.9, -3.0], [-3.0, -3.0]])

    def simulation():
        return _sim(topology.scoop(6, kappa=2.3, f_p=0.8, curvature_rad=0.4), n_tracers=7,
                    arena_diameter=12, n_reinjectors=3, f_p=0.8)

    big = simulation()
    place(big, np.vstack([sim.pos[:6], far, sim.pos[6:]]))
    engine_forces(big)  # a full sweep: every force is now due
    n_beads, _, tracer_lists, live = big.lists
    moved = 8
    big.pos[moved] += [0.04, 0.02]
    live.moved[moved] = 1
    live.moved_list[0] = moved
    live.counts[engine.MOVED] = 1
    engine.next_live(n_beads, tracer_lists, live)
    live_now = set(live.members[: live.counts[engine.LIVE]].tolist())
    assert {7, 8} <= live_now and not {6, 9} & live_now
    partial = engine_forces(big)
    full = simulation()
    place(full, big.pos.copy())
    due = [*range(n_beads), *sorted(live_now)]  # a tracer that is not live keeps a stale entry
    expected = engine_forces(full)
    assert np.abs(expected[6:9]).max(axis=1).min() > 1.0  # the row pushes
    np.testing.assert_array_equal(partial[due], expected[due])


#: Every topology of the atlas, with κ > 0 and a curvature where it has one.
TOPOLOGIES = {
    "linear": lambda: topology.linear(7, kappa=2.0, f_p=0.8),
    "split_tail": lambda: topology.split_tail(6, branch=3, kappa=2.0, f_p=0.8),
    "starfish": lambda: topology.starfish(3, 3, kappa=2.0, f_p=0.8),
    "snake": lambda: topology.snake(7, kappa=2.0, f_p=0.8, head_f_p=0.3, head_gamma=4.0),
    "scoop": lambda: topology.scoop(7, kappa=3.0, f_p=0.8, curvature_rad=0.3),
}


def _spread_tree(bonds, n, rng):
    """Unit bonds laid out from bead 0 outwards: each bead's children fan out 1.1 rad apart
    around its own direction, each turned by up to ±0.35 rad more, so every angle is bent and
    no two unbonded beads touch."""
    neighbours = {i: [] for i in range(n)}
    for a, b in bonds.tolist():
        neighbours[a].append(b)
        neighbours[b].append(a)
    pos, heading = np.zeros((n, 2)), np.zeros(n)
    seen, queue = {0}, [0]
    heading[0] = 0.4
    while queue:
        bead = queue.pop(0)
        children = [c for c in neighbours[bead] if c not in seen]
        fan = 1.1 if bead else 2 * np.pi / max(len(children), 1)  # the root's all around
        for k, child in enumerate(children):
            turn = (k - (len(children) - 1) / 2) * fan + rng.uniform(-0.35, 0.35)
            heading[child] = heading[bead] + turn
            pos[child] = pos[bead] + [np.cos(heading[child]), np.sin(heading[child])]
            seen.add(child)
            queue.append(child)
    return pos


@pytest.mark.parametrize("name", sorted(TOPOLOGIES))
def test_bond_and_bending_forces_of_every_topology(name):
    """On each topology of the design atlas, bent out of its rest shape in the middle of an
    empty arena (no tracer, no wall in reach): the engine's bond and bending forces are minus
    the gradient of the design card's energy (central differences), and, being internal, they
    carry no net force and no net torque about any point (momentum and angular momentum);
    the active force on every bead is f_p,i/deg_i along each of its bonds."""
    filament = TOPOLOGIES[name]()
    sim = _sim(filament, n_tracers=0, arena_diameter=40, f_p=0.8)
    rng = np.random.default_rng(3)
    pos = _spread_tree(filament.bonds, len(sim.pos), rng)
    pos += rng.normal(0.0, 0.05, pos.shape)  # bonds stretched and squeezed
    pos -= pos.mean(axis=0)  # the arena's centre, far from the wall
    place(sim, pos)
    fp_share, k_bond, kappa = sim.fp_share.copy(), sim.params.k_bond, sim.kappa.copy()
    sim.fp_share[:], sim.params.k_bond, sim.kappa[:] = 0.0, 0.0, 0.0
    wca = engine_forces(sim)  # WCA alone: nothing may touch, or it would hide in the check
    assert np.abs(wca).max() == 0.0, np.abs(wca).max()
    sim.params.k_bond, sim.kappa[:] = k_bond, kappa
    for term in ("bond", "bend"):
        saved = sim.params.k_bond, sim.kappa.copy()
        if term == "bond":
            sim.kappa[:] = 0.0
        else:
            sim.params.k_bond = 0.0
        force = engine_forces(sim)
        sim.params.k_bond, sim.kappa[:] = saved
        index = {"bond": 1, "bend": 2}[term]

        def energy(p, index=index):
            return _reference_energy(p, sim, filament)[index]

        expected = -numeric_gradient(energy, pos, h=1e-6)
        scale = np.abs(expected).max()
        assert scale > 0.5, f"{term}: the conformation must exercise it"
        assert np.abs(force - expected).max() <= 1e-6 * scale, (term, np.abs(
            force - expected).max())
        assert np.abs(force.sum(axis=0)).max() <= 1e-9 * scale, (term, "net force")
        for origin in (np.zeros(2), np.array([3.0, -7.0])):
            r = pos - origin
            torque = float(np.sum(r[:, 0] * force[:, 1] - r[:, 1] * force[:, 0]))
            assert abs(torque) <= 1e-8 * scale * np.abs(r).max(), (term, "net torque", origin)
    sim.params.k_bond, sim.kappa[:] = 0.0, 0.0
    sim.fp_share[:] = fp_share
    active = engine_forces(sim)
    assert active == pytest.approx(_reference_active(pos, filament, len(pos)), abs=1e-12)
