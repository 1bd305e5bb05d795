"""Bond graphs of active filaments: the paper's linear chain and the robot design atlas.

A :class:`Topology` is a set of directed bonds (tail → head, the direction the active force
pushes), bending triplets with their own κ and preferred signed turning angle ψ₀, and per-bead
activity f_p and friction γ. Bead 0 is the tail of a linear chain and bead N−1 its head, so the
chain is published head first by reversing it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class Topology:
    """Beads, bonds and triplets of a filament (σ, τ̃ units).

    Attributes:
        n_beads: Number of beads N.
        bonds: Directed bonds (tail, head), shape (n_bonds, 2).
        triplets: Bending triplets (i, j, k) with j in the middle, shape (n_triplets, 2).
        kappa: Bending stiffness of each triplet (kT).
        psi0: Preferred signed turning angle of each triplet (rad); 0 = straight (θ₀ = π).
        f_p: Active force of each bead (kT/σ).
        gamma: Friction of each bead (kT τ̃/σ²).
        head: Index of the leading bead (first in /chain).
        order: Bead order published on /chain (head first, along the backbone).
    """

    n_beads: int
    bonds: np.ndarray
    triplets: np.ndarray
    kappa: np.ndarray
    psi0: np.ndarray
    f_p: np.ndarray
    gamma: np.ndarray
    head: int
    order: np.ndarray
    name: str = "linear"
    meta: dict = field(default_factory=dict)

    def fp_share(self) -> np.ndarray:
        """f_p,i / (bonds of bead i): the active force each bond of bead i contributes."""
        degree = np.bincount(self.bonds.ravel(), minlength=self.n_beads).astype(np.float64)
        return np.divide(self.f_p, degree, out=np.zeros(self.n_beads), where=degree > 0)

    def exclusions(self) -> tuple[np.ndarray, np.ndarray]:
        """CSR lists of directly bonded partners of each bead (WCA is off for those pairs)."""
        partners: list[list[int]] = [[] for _ in range(self.n_beads)]
        for i, j in self.bonds:
            partners[int(i)].append(int(j))
            partners[int(j)].append(int(i))
        start = np.zeros(self.n_beads + 1, dtype=np.int64)
        start[1:] = np.cumsum([len(p) for p in partners])
        flat = np.array([j for p in partners for j in p], dtype=np.int64)
        return start, flat

    @property
    def contour_length(self) -> float:
        """ℓ_c = (number of bonds along the published backbone) × b, b = 1 σ."""
        return float(len(self.order) - 1)


def _triplets_of(bonds: np.ndarray) -> np.ndarray:
    """Every (i, j, k) with bonds i → j and j → k, the path through j in bond direction."""
    incoming: dict[int, list[int]] = {}
    for i, j in bonds:
        incoming.setdefault(int(j), []).append(int(i))
    out = [(i, int(j), int(k)) for j, k in bonds for i in incoming.get(int(j), [])]
    return np.array(out, dtype=np.int64).reshape(-1, 3)


def _build(n: int, bonds: list[tuple[int, int]], *, kappa: float, f_p: float, head: int,
           order: list[int], name: str, psi0: float = 0.0, **meta: object) -> Topology:
    bonds_arr = np.array(bonds, dtype=np.int64).reshape(-1, 2)
    trip = _triplets_of(bonds_arr)
    return Topology(n_beads=n, bonds=bonds_arr, triplets=trip,
                    kappa=np.full(len(trip), float(kappa)), psi0=np.full(len(trip), psi0),
                    f_p=np.full(n, float(f_p)), gamma=np.ones(n), head=head,
                    order=np.array(order, dtype=np.int64), name=name, meta=dict(meta))


def linear(n_beads: int, *, kappa: float = 1.0, f_p: float = 1.0) -> Topology:
    """The paper's chain: bonds i → i+1, bead N−1 leads."""
    return _build(n_beads, [(i, i + 1) for i in range(n_beads - 1)], kappa=kappa, f_p=f_p,
                  head=n_beads - 1, order=list(range(n_beads - 1, -1, -1)), name="linear")


def split_tail(n_beads: int, *, branch: int = 3, kappa: float = 1.0, f_p: float = 1.0) -> Topology:
    """A linear chain of ``n_beads`` whose tail bead also drags a side branch of ``branch``."""
    chain = [(i, i + 1) for i in range(n_beads - 1)]
    extra = [(n_beads + k, n_beads + k + 1 if k + 1 < branch else 1) for k in range(branch)]
    # The branch runs from its free end n_beads into bead 1, so it is pulled along too.
    return _build(n_beads + branch, chain + extra, kappa=kappa, f_p=f_p, head=n_beads - 1,
                  order=list(range(n_beads - 1, -1, -1)), name="split_tail", branch=branch)


def starfish(arms: int = 3, arm_beads: int = 4, *, kappa: float = 1.0,
             f_p: float = 1.0) -> Topology:
    """A central bead with ``arms`` arms pointing outwards (each arm pushes away from the hub)."""
    bonds, order = [], [0]
    for a in range(arms):
        previous = 0
        for k in range(arm_beads):
            bead = 1 + a * arm_beads + k
            bonds.append((previous, bead))
            previous = bead
    first_arm = list(range(arm_beads, 0, -1)) + [0]
    order = first_arm + list(range(1 + arm_beads, 1 + 2 * arm_beads))
    return _build(1 + arms * arm_beads, bonds, kappa=kappa, f_p=f_p, head=arm_beads,
                  order=order, name="starfish", arms=arms, arm_beads=arm_beads)


def snake(n_beads: int, *, kappa: float = 1.0, f_p: float = 1.0, head_f_p: float = 0.5,
          head_gamma: float = 1.0) -> Topology:
    """A linear chain whose leading bead is slow (smaller f_p) or heavy (larger γ)."""
    topo = linear(n_beads, kappa=kappa, f_p=f_p)
    topo.f_p[topo.head] = head_f_p
    topo.gamma[topo.head] = head_gamma
    topo.name = "snake"
    topo.meta = {"head_f_p": head_f_p, "head_gamma": head_gamma}
    return topo


def scoop(n_beads: int, *, kappa: float = 10.0, f_p: float = 1.0,
          curvature_rad: float = 0.15) -> Topology:
    """A linear chain with imposed curvature: every triplet prefers a turn of ``curvature_rad``."""
    topo = linear(n_beads, kappa=kappa, f_p=f_p)
    topo.psi0[:] = curvature_rad
    topo.name = "scoop"
    topo.meta = {"curvature_rad": curvature_rad}
    return topo


def many(topology: Topology, copies: int) -> Topology:
    """``copies`` disconnected copies of a topology (for sampling many small chains at once)."""
    n = topology.n_beads
    shift = (np.arange(copies) * n)[:, None, None]
    return Topology(
        n_beads=n * copies,
        bonds=(topology.bonds[None] + shift).reshape(-1, 2),
        triplets=(topology.triplets[None] + shift).reshape(-1, 3),
        kappa=np.tile(topology.kappa, copies), psi0=np.tile(topology.psi0, copies),
        f_p=np.tile(topology.f_p, copies), gamma=np.tile(topology.gamma, copies),
        head=topology.head, order=topology.order.copy(), name=f"{copies}x{topology.name}",
        meta={"copies": copies, "copy_beads": n},
    )
