"""Numba kernels of the Brownian-dynamics engine (paper Methods, SI section 2; design card).

Overdamped Euler–Maruyama: x ← x + (dt/γ) F + √(2 kT dt/γ) ξ, with ξ on beads only (tracers are
athermal). Forces:

- WCA between all pairs, σ_ij the arithmetic mean, cut at 2^(1/6) σ_ij, ε = 1; directly bonded
  beads excluded. Stationary wall and re-injector beads interact with everything that moves.
- Harmonic bonds U = (k_b/2)(r − 1)², k_b = 4000 (the design's force-constant reading).
- Bending U = (κ/2)(ψ − ψ₀)² per triplet, ψ the signed turning angle between consecutive bonds
  (ψ = π − θ for the paper's bond angle θ, so ψ₀ = 0 is the paper's θ₀ = π).
- Active force: each bond (tail → head) pushes both its beads along its unit vector with
  f_p,i / (number of bonds of bead i); for a linear chain f_p/2 (t̂_{i−1,i} + t̂_{i,i+1}) inside
  and f_p t̂ at the ends.

Pairs come from two Verlet lists (skin) built over a cell grid that holds the static beads
too: the beads' list, rebuilt when anything has moved half a skin since its build, and the
tracers' list, rebuilt when a tracer has. Tracers are athermal, so most of them sit still most
of the time: only the live tracers (near a bead, or moved at the last step, or a partner of one
that moved) have their forces summed and are integrated. Any other tracer's force would come
out exactly as at its last sum, which did not move it, so skipping it changes no bit of the
trajectory. Arrays are preallocated; the step loop allocates nothing.
"""

from __future__ import annotations

from collections import namedtuple

import numba
import numpy as np

WCA_CUT = 2.0 ** (1.0 / 6.0)

OK, NONFINITE, OVERLAP, ESCAPED, LIST_FULL = 0, 1, 2, 3, 4
STATUS_TEXT = {
    NONFINITE: "a position became NaN or infinite",
    OVERLAP: "a blown-up overlap (a particle jumped more than 0.25 σ in one step)",
    ESCAPED: "a particle left the arena through the wall",
}
MAX_STEP = 0.25

Live = namedtuple("Live", "flags members moved moved_list mark rows near counts rstart rrows")
Live.__doc__ = """The live set of :func:`compute_forces` (arrays of length n unless noted).

``flags``/``members``: live flag per particle (beads always 1) and the live tracers;
``moved``/``moved_list``: tracers whose position changed this step; ``mark``/``rows``: scratch
for the rows to visit; ``near``: tracers in the beads' list; ``counts`` (4): live, moved, near,
rows; ``rstart`` (N_t + 1)/``rrows`` (list capacity): the reverse index of the tracers' list
(:func:`build_reverse`).
"""
LIVE, MOVED, NEAR, ROWS = 0, 1, 2, 3


@numba.njit(cache=True)
def build_neighbours(pos: np.ndarray, sig: np.ndarray, static: np.ndarray, static_sig: np.ndarray,
                     excl_start: np.ndarray, excl: np.ndarray, skin: float, half_box: float,
                     first: int, last: int, nbr_start: np.ndarray, nbr: np.ndarray,
                     wnbr_start: np.ndarray, wnbr: np.ndarray, cell_head: np.ndarray,
                     cell_next: np.ndarray, scell_head: np.ndarray,
                     scell_next: np.ndarray) -> bool:
    """Lists of particles ``first ≤ i < last``: mobile partners j > i and static partners.

    ``nbr_start[i − first]`` indexes ``nbr``; False if a list overflowed. The static beads must
    already be in ``scell_head``/``scell_next`` (:func:`sort_static`, once).
    """
    n = pos.shape[0]
    side = int(np.sqrt(cell_head.shape[0]))
    cell = 2.0 * half_box / side
    cell_head[:] = -1
    for i in range(n):
        cx = min(max(int((pos[i, 0] + half_box) / cell), 0), side - 1)
        cy = min(max(int((pos[i, 1] + half_box) / cell), 0), side - 1)
        c = cx * side + cy
        cell_next[i] = cell_head[c]
        cell_head[c] = i
    count = 0
    wcount = 0
    for i in range(first, last):
        nbr_start[i - first] = count
        wnbr_start[i - first] = wcount
        cx = min(max(int((pos[i, 0] + half_box) / cell), 0), side - 1)
        cy = min(max(int((pos[i, 1] + half_box) / cell), 0), side - 1)
        for ox in range(max(cx - 1, 0), min(cx + 2, side)):
            for oy in range(max(cy - 1, 0), min(cy + 2, side)):
                c = ox * side + oy
                j = cell_head[c]
                while j >= 0:
                    if j > i:
                        reach = WCA_CUT * 0.5 * (sig[i] + sig[j]) + skin
                        dx = pos[i, 0] - pos[j, 0]
                        dy = pos[i, 1] - pos[j, 1]
                        if dx * dx + dy * dy < reach * reach:
                            excluded = False
                            for e in range(excl_start[i], excl_start[i + 1]):
                                if excl[e] == j:
                                    excluded = True
                            if not excluded:
                                if count >= nbr.shape[0]:
                                    return False
                                nbr[count] = j
                                count += 1
                    j = cell_next[j]
                k = scell_head[c]
                while k >= 0:
                    reach = WCA_CUT * 0.5 * (sig[i] + static_sig[k]) + skin
                    dx = pos[i, 0] - static[k, 0]
                    dy = pos[i, 1] - static[k, 1]
                    if dx * dx + dy * dy < reach * reach:
                        if wcount >= wnbr.shape[0]:
                            return False
                        wnbr[wcount] = k
                        wcount += 1
                    k = scell_next[k]
    nbr_start[last - first] = count
    wnbr_start[last - first] = wcount
    return True


@numba.njit(cache=True)
def sort_static(static: np.ndarray, half_box: float, scell_head: np.ndarray,
                scell_next: np.ndarray) -> None:
    """Sort the stationary beads into the cell grid (once: they never move)."""
    side = int(np.sqrt(scell_head.shape[0]))
    cell = 2.0 * half_box / side
    scell_head[:] = -1
    for k in range(static.shape[0]):
        cx = min(max(int((static[k, 0] + half_box) / cell), 0), side - 1)
        cy = min(max(int((static[k, 1] + half_box) / cell), 0), side - 1)
        c = cx * side + cy
        scell_next[k] = scell_head[c]
        scell_head[c] = k


@numba.njit(cache=True)
def build_reverse(n_beads: int, n: int, tl: tuple, rstart: np.ndarray, rrows: np.ndarray) -> None:
    """For every tracer j, the rows i < j of the tracers' list that hold it, ascending.

    ``rrows[rstart[j − n_beads]:rstart[j − n_beads + 1]]``; built after each tracer-list build.
    """
    n_t = n - n_beads
    rstart[:] = 0
    for e in range(tl[0][n_t]):
        rstart[tl[1][e] - n_beads + 1] += 1
    for o in range(n_t):
        rstart[o + 1] += rstart[o]
    for o in range(n_t):
        for e in range(tl[0][o], tl[0][o + 1]):
            j = tl[1][e] - n_beads
            rrows[rstart[j]] = o + n_beads
            rstart[j] += 1
    for o in range(n_t, 0, -1):
        rstart[o] = rstart[o - 1]
    rstart[0] = 0


@numba.njit(cache=True, inline="always")
def _add(i: int, flags: np.ndarray, members: np.ndarray, counts: np.ndarray, slot: int) -> None:
    if not flags[i]:
        flags[i] = 1
        members[counts[slot]] = i
        counts[slot] += 1


@numba.njit(cache=True)
def collect_near(n_beads: int, bl: tuple, live: Live) -> None:
    """The tracers in the beads' list (within reach of a bead), after each bead-list build."""
    live.counts[NEAR] = 0
    for e in range(bl[0][n_beads]):
        if bl[1][e] >= n_beads:
            _add(bl[1][e], live.mark, live.near, live.counts, NEAR)
    for k in range(live.counts[NEAR]):
        live.mark[live.near[k]] = 0


@numba.njit(cache=True)
def live_all(n_beads: int, n: int, live: Live) -> None:
    """Every tracer live: at the start of each block, after a tracer-list build, after a set.

    The beads' flags are set too: their rows are always summed whole.
    """
    live.moved[:] = 0
    live.flags[:n_beads] = 1
    for i in range(n_beads, n):
        live.flags[i] = 1
        live.members[i - n_beads] = i
    live.counts[LIVE] = n - n_beads
    live.counts[MOVED] = 0


@numba.njit(cache=True)
def next_live(n_beads: int, tl: tuple, live: Live) -> None:
    """The live tracers of the next step: those near a bead, those that moved, their partners."""
    flags, members, counts = live.flags, live.members, live.counts
    for k in range(counts[LIVE]):
        flags[members[k]] = 0
    counts[LIVE] = 0
    for k in range(counts[MOVED]):
        m = live.moved_list[k]
        live.moved[m] = 0
        _add(m, flags, members, counts, LIVE)
        o = m - n_beads
        for e in range(tl[0][o], tl[0][o + 1]):
            _add(tl[1][e], flags, members, counts, LIVE)
        for e in range(live.rstart[o], live.rstart[o + 1]):
            _add(live.rrows[e], flags, members, counts, LIVE)
    counts[MOVED] = 0
    for k in range(counts[NEAR]):
        _add(live.near[k], flags, members, counts, LIVE)


@numba.njit(cache=True, inline="always")
def _wca(dx: float, dy: float, s: float) -> tuple[float, float]:
    """WCA force on the first particle of a pair at separation (dx, dy); zero beyond the cut."""
    r2 = dx * dx + dy * dy
    cut = WCA_CUT * s
    if r2 >= cut * cut:
        return 0.0, 0.0
    inv2 = s * s / r2
    inv6 = inv2 * inv2 * inv2
    scale = 24.0 * inv6 * (2.0 * inv6 - 1.0) / r2
    return scale * dx, scale * dy


@numba.njit(cache=True)
def _rows(pos: np.ndarray, sig: np.ndarray, static: np.ndarray, static_sig: np.ndarray,
          rows: np.ndarray, n_rows: int, first: int, lists: tuple, flags: np.ndarray,
          force: np.ndarray) -> None:
    """Pair forces of the given rows of a list: every pair of a row whose particle is flagged,
    only the pairs with a flagged partner in the others."""
    start, partners, wstart, wpartners = lists
    for r in range(n_rows):
        i = rows[r]
        xi, yi = pos[i, 0], pos[i, 1]
        whole = flags[i]
        fx, fy = 0.0, 0.0
        o = i - first
        for e in range(start[o], start[o + 1]):
            j = partners[e]
            if whole or flags[j]:
                gx, gy = _wca(xi - pos[j, 0], yi - pos[j, 1], 0.5 * (sig[i] + sig[j]))
                fx += gx
                fy += gy
                force[j, 0] -= gx
                force[j, 1] -= gy
        if whole:
            for e in range(wstart[o], wstart[o + 1]):
                k = wpartners[e]
                gx, gy = _wca(xi - static[k, 0], yi - static[k, 1],
                              0.5 * (sig[i] + static_sig[k]))
                fx += gx
                fy += gy
        force[i, 0] += fx
        force[i, 1] += fy


@numba.njit(cache=True)
def compute_forces(pos: np.ndarray, sig: np.ndarray, static: np.ndarray, static_sig: np.ndarray,
                   lists: tuple, bonds: np.ndarray, k_bond: float, triplets: np.ndarray,
                   kappa: np.ndarray, psi0: np.ndarray, fp_share: np.ndarray,
                   force: np.ndarray) -> None:
    """All deterministic forces on the beads and the live tracers into ``force``.

    ``lists`` is ``(n_beads, bead_lists, tracer_lists, live)``, each lists tuple being
    ``(start, partners, static_start, static_partners)``, beads first, then tracers, and
    ``live`` (:class:`Live`) the tracers whose force is due (:func:`live_all`,
    :func:`next_live`). A tracer that is not live has not moved, and nor has any partner,
    since its force was last summed: that force is unchanged and it does not move, so it is
    skipped (its entry is stale). Rows run in ascending order and pairs in list order, so a
    live tracer's force is summed in exactly the order of a full sweep, bit for bit.
    """
    n_beads, bl, tl, live = lists
    flags, members, mark, rows = live.flags, live.members, live.mark, live.rows
    counts = live.counts
    for i in range(n_beads):
        force[i, 0] = 0.0
        force[i, 1] = 0.0
    for k in range(counts[LIVE]):
        force[members[k], 0] = 0.0
        force[members[k], 1] = 0.0
    for i in range(n_beads):
        rows[i] = i
    _rows(pos, sig, static, static_sig, rows, n_beads, 0, bl, flags, force)
    counts[ROWS] = 0
    for k in range(counts[LIVE]):
        t = members[k]
        _add(t, mark, rows, counts, ROWS)
        for e in range(live.rstart[t - n_beads], live.rstart[t - n_beads + 1]):
            _add(live.rrows[e], mark, rows, counts, ROWS)
    n_rows = counts[ROWS]
    rows[:n_rows].sort()
    for r in range(n_rows):
        mark[rows[r]] = 0
    _rows(pos, sig, static, static_sig, rows, n_rows, n_beads, tl, flags, force)
    for b in range(bonds.shape[0]):
        i, j = bonds[b, 0], bonds[b, 1]
        dx = pos[j, 0] - pos[i, 0]
        dy = pos[j, 1] - pos[i, 1]
        r = np.sqrt(dx * dx + dy * dy)
        ux, uy = dx / r, dy / r
        pull = k_bond * (r - 1.0)
        force[i, 0] += pull * ux + fp_share[i] * ux
        force[i, 1] += pull * uy + fp_share[i] * uy
        force[j, 0] += -pull * ux + fp_share[j] * ux
        force[j, 1] += -pull * uy + fp_share[j] * uy
    for t in range(triplets.shape[0]):
        if kappa[t] == 0.0:
            continue
        i, j, k = triplets[t, 0], triplets[t, 1], triplets[t, 2]
        ux, uy = pos[j, 0] - pos[i, 0], pos[j, 1] - pos[i, 1]
        vx, vy = pos[k, 0] - pos[j, 0], pos[k, 1] - pos[j, 1]
        c = ux * vy - uy * vx
        d = ux * vx + uy * vy
        psi = np.arctan2(c, d)
        norm = c * c + d * d
        torque = -kappa[t] * (psi - psi0[t]) / norm
        # ∂ψ/∂u = (d (v_y, −v_x) − c v)/|u|²|v|²; ∂ψ/∂v = (d (−u_y, u_x) − c u)/|u|²|v|².
        gux, guy = d * vy - c * vx, -d * vx - c * vy
        gvx, gvy = -d * uy - c * ux, d * ux - c * uy
        force[i, 0] -= torque * gux
        force[i, 1] -= torque * guy
        force[j, 0] += torque * (gux - gvx)
        force[j, 1] += torque * (guy - gvy)
        force[k, 0] += torque * gvx
        force[k, 1] += torque * gvy


@numba.njit(cache=True)
def total_energy(pos: np.ndarray, sig: np.ndarray, static: np.ndarray, static_sig: np.ndarray,
                 excl_start: np.ndarray, excl: np.ndarray, bonds: np.ndarray, k_bond: float,
                 triplets: np.ndarray, kappa: np.ndarray, psi0: np.ndarray) -> np.ndarray:
    """(U_WCA, U_bond, U_bend) by direct summation over all pairs (no neighbour list)."""
    n = pos.shape[0]
    out = np.zeros(3)
    for i in range(n):
        for j in range(i + 1, n + static.shape[0]):
            if j < n:
                excluded = False
                for e in range(excl_start[i], excl_start[i + 1]):
                    if excl[e] == j:
                        excluded = True
                if excluded:
                    continue
                dx, dy, s = pos[i, 0] - pos[j, 0], pos[i, 1] - pos[j, 1], 0.5 * (sig[i] + sig[j])
            else:
                k = j - n
                dx, dy = pos[i, 0] - static[k, 0], pos[i, 1] - static[k, 1]
                s = 0.5 * (sig[i] + static_sig[k])
            r2 = dx * dx + dy * dy
            if r2 < (WCA_CUT * s) ** 2:
                inv6 = (s * s / r2) ** 3
                out[0] += 4.0 * (inv6 * inv6 - inv6) + 1.0
    for b in range(bonds.shape[0]):
        i, j = bonds[b, 0], bonds[b, 1]
        r = np.sqrt((pos[j, 0] - pos[i, 0]) ** 2 + (pos[j, 1] - pos[i, 1]) ** 2)
        out[1] += 0.5 * k_bond * (r - 1.0) ** 2
    for t in range(triplets.shape[0]):
        i, j, k = triplets[t, 0], triplets[t, 1], triplets[t, 2]
        ux, uy = pos[j, 0] - pos[i, 0], pos[j, 1] - pos[i, 1]
        vx, vy = pos[k, 0] - pos[j, 0], pos[k, 1] - pos[j, 1]
        psi = np.arctan2(ux * vy - uy * vx, ux * vx + uy * vy)
        out[2] += 0.5 * kappa[t] * (psi - psi0[t]) ** 2
    return out


@numba.njit(cache=True)
def advance(pos: np.ndarray, ref_b: np.ndarray, ref_t: np.ndarray, sig: np.ndarray,
            dt_over_gamma: np.ndarray, noise_amp: np.ndarray, static: np.ndarray,
            static_sig: np.ndarray, excl_start: np.ndarray, excl: np.ndarray, bonds: np.ndarray,
            k_bond: float, triplets: np.ndarray, kappa: np.ndarray, psi0: np.ndarray,
            fp_share: np.ndarray, noise: np.ndarray, skin: float, half_box: float,
            wall_r2: float, lists: tuple, cells: tuple, force: np.ndarray,
            stats: np.ndarray) -> tuple[int, int, int]:
    """Take ``noise.shape[0]`` steps in place; ``noise`` holds ξ for the beads.

    Two Verlet lists: the beads' (partners j > i among everything) is checked against
    ``ref_b``, the positions of every particle at its last build; the tracers' (tracer pairs)
    against ``ref_t``. Only the thermal beads move at every step, so the tracers' list is
    rebuilt rarely. ``stats`` counts bead and tracer rebuilds.
    Returns ``(status, step, particle)``; status 0 when every step was taken.
    """
    n = pos.shape[0]
    n_beads, bl, tl, live = lists
    members, counts = live.members, live.counts
    cell_head, cell_next, scell_head, scell_next = cells
    limit = (0.5 * skin) ** 2
    live_all(n_beads, n, live)
    for step in range(noise.shape[0]):
        compute_forces(pos, sig, static, static_sig, lists, bonds, k_bond, triplets, kappa,
                       psi0, fp_share, force)
        rebuild_b = False
        rebuild_t = False
        for k in range(n_beads + counts[LIVE]):
            i = k if k < n_beads else members[k - n_beads]
            dx = dt_over_gamma[i] * force[i, 0]
            dy = dt_over_gamma[i] * force[i, 1]
            if i < n_beads:
                dx += noise_amp[i] * noise[step, i, 0]
                dy += noise_amp[i] * noise[step, i, 1]
            elif dx == 0.0 and dy == 0.0:
                continue
            if not (dx * dx + dy * dy <= MAX_STEP * MAX_STEP):
                return (OVERLAP if np.isfinite(dx + dy) else NONFINITE), step, i
            x = pos[i, 0] + dx
            y = pos[i, 1] + dy
            if i >= n_beads:
                if x == pos[i, 0] and y == pos[i, 1]:
                    continue  # a push below the last bit of the position
                _add(i, live.moved, live.moved_list, counts, MOVED)
            pos[i, 0] = x
            pos[i, 1] = y
            if not (x * x + y * y <= wall_r2):
                return (ESCAPED if np.isfinite(x + y) else NONFINITE), step, i
            ex, ey = x - ref_b[i, 0], y - ref_b[i, 1]
            if ex * ex + ey * ey > limit:
                rebuild_b = True
            if i >= n_beads:
                ex, ey = x - ref_t[i, 0], y - ref_t[i, 1]
                if ex * ex + ey * ey > limit:
                    rebuild_t = True
        if rebuild_t:
            ref_t[:] = pos
            stats[1] += 1
            if not build_neighbours(pos, sig, static, static_sig, excl_start, excl, skin,
                                    half_box, n_beads, n, tl[0], tl[1], tl[2], tl[3],
                                    cell_head, cell_next, scell_head, scell_next):
                return LIST_FULL, step, -1
            build_reverse(n_beads, n, tl, live.rstart, live.rrows)
        if rebuild_b or rebuild_t:
            ref_b[:] = pos
            stats[0] += 1
            if not build_neighbours(pos, sig, static, static_sig, excl_start, excl, skin,
                                    half_box, 0, n_beads, bl[0], bl[1], bl[2], bl[3],
                                    cell_head, cell_next, scell_head, scell_next):
                return LIST_FULL, step, -1
            collect_near(n_beads, bl, live)
        if rebuild_t:
            live_all(n_beads, n, live)
        else:
            next_live(n_beads, tl, live)
    return OK, noise.shape[0], -1
