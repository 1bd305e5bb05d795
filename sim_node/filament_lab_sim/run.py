"""Driving the engine: set-up from parameters, blocks of steps, guards, checkpoints, recording.

The noise comes from numpy's PCG64 Generator in blocks (its state is saved in checkpoints), so
the same seed gives a bit-identical trajectory and a resumed run continues bit-identically. The
Verlet list is rebuilt from the positions of its last build on resume, so pair sums run in the
same order.
"""

from __future__ import annotations

import json
import math
import os
import time
import zipfile
import zlib
from pathlib import Path
from typing import Any

import numpy as np
from filament_lab_bags import __version__ as bags_version
from filament_lab_bags.contract import Arena
from filament_lab_bags.errors import FilamentLabError
from filament_lab_bags.values import is_real, whole
from filament_lab_bags.writer import BagWriter

from . import engine
from . import topology as topo
from .geometry import WALL_SIGMA, layout, place_tracers, reinjectors, wall_beads
from .model import ParameterError, SimParams

BLOCK_STEPS = 5000


class SimulationError(FilamentLabError):
    """A guard stopped the run (NaN, a blown-up overlap, a particle outside the wall)."""


#: Most arms of a starfish: arms leave the centre bead one σ apart, so seven overlap at once.
MAX_ARMS = 6


#: The arguments each topology takes in ``topology_args``: (whole number?, lowest, highest).
#: A branch or arm longer than the arena fails the layout check that follows.
TOPOLOGY_ARGS: dict[str, dict[str, tuple[bool, float, float]]] = {
    "linear": {},
    "split_tail": {"branch": (True, 1, 10_000)},
    "starfish": {"arms": (True, 1, MAX_ARMS), "arm_beads": (True, 1, 10_000)},  # see below
    "snake": {"head_f_p": (False, 0.0, 1e6), "head_gamma": (False, 1e-6, 1e6)},
    "scoop": {"curvature_rad": (False, -math.pi, math.pi)},
}


def topology_args(params: SimParams) -> dict[str, Any]:
    """``params.topology_args`` checked against :data:`TOPOLOGY_ARGS` (whole numbers as int).

    Raises:
        ParameterError: An argument the topology does not take, or a value out of range.
    """
    spec = dict(TOPOLOGY_ARGS[params.topology])
    if params.topology == "starfish":  # two arms across the arena, and the hub between them
        spec["arm_beads"] = (True, 1, max(1, int((params.arena_diameter - 3) // 2)))
    out: dict[str, Any] = {}
    for key, value in params.topology_args.items():
        if key not in spec:
            known = ", ".join(spec) if spec else "none"
            raise ParameterError(f"topology_args: {params.topology} takes no argument {key!r} "
                                 f"(it takes: {known})")
        is_int, low, high = spec[key]
        typed = whole(value) if is_int else (float(value) if is_real(value) else None)
        if typed is None or not low <= typed <= high:
            what = "a whole number" if is_int else "a number"
            raise ParameterError(f"topology_args: {key} of {params.topology} must be {what} "
                                 f"from {low:g} to {high:g}, got {value!r}")
        out[key] = typed
    return out


def build_topology(params: SimParams) -> topo.Topology:
    """The filament of ``params`` (its topology, κ, f_p and extra arguments)."""
    args = topology_args(params)
    kw: dict[str, Any] = dict(kappa=params.kappa, f_p=params.f_p)
    if params.topology == "linear":
        return topo.linear(params.n_beads, **kw)
    if params.topology == "split_tail":
        return topo.split_tail(params.n_beads, **kw, **args)
    if params.topology == "starfish":
        arms = args.pop("arms", 3)
        arm_beads = args.pop("arm_beads", max((params.n_beads - 1) // arms, 1))
        if not 2 * arm_beads + 3 <= params.arena_diameter:
            raise ParameterError(f"topology_args: arm_beads must be a whole number from 1 "
                                 f"to {int((params.arena_diameter - 3) // 2)} (two arms "
                                 f"across the arena of {params.arena_diameter:g} σ), got "
                                 f"{arm_beads!r}")
        return topo.starfish(arms, arm_beads, **kw)
    if params.topology == "snake":
        return topo.snake(params.n_beads, **kw, **args)
    return topo.scoop(params.n_beads, **kw, **args)


def check_layout(params: SimParams, filament: topo.Topology) -> np.ndarray:
    """The filament's initial layout (σ, centred), checked to fit inside the wall and the
    re-injectors whatever its rotation.

    Raises:
        ParameterError: It does not fit (the message gives both radii).
    """
    beads = layout(filament)
    inner = params.arena_diameter / 2 - 1.0 - (np.sqrt(3) if params.n_reinjectors else 0.0)
    reach = float(np.hypot(beads[:, 0], beads[:, 1]).max())
    if reach > inner:
        raise ParameterError(f"the filament's initial layout reaches {reach:.1f} σ from the "
                             f"centre, past the {inner:.1f} σ free inside the arena (more "
                             "arena_diameter, or fewer beads)")
    return beads


class Simulation:
    """One Brownian-dynamics system in σ, τ̃ units.

    Args:
        params: Validated parameters.
        filament: A topology to use instead of the one ``params`` describes (tests, sweeps).
    """

    def __init__(self, params: SimParams, *, filament: topo.Topology | None = None) -> None:
        self.params = params.validate()
        self.filament = filament or build_topology(params)
        p, f = self.params, self.filament
        seeds = np.random.SeedSequence(p.seed).spawn(2)
        setup_rng = np.random.default_rng(seeds[0])
        self.noise_rng = np.random.Generator(np.random.PCG64(seeds[1]))
        self.static = np.vstack([wall_beads(p.arena_diameter),
                                 reinjectors(p.arena_diameter, p.n_reinjectors)])
        self.static_sig = np.full(len(self.static), WALL_SIGMA)
        angle = setup_rng.uniform(0, 2 * np.pi)
        rot = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
        beads = check_layout(p, f) @ rot.T
        try:
            tracers = place_tracers(
                setup_rng, p.n_tracers, radius=p.arena_diameter / 2 - 0.9, sigma=p.tracer_diameter,
                obstacles=np.vstack([beads, self.static]),
                obstacle_sigma=np.concatenate([np.ones(len(beads)), self.static_sig]))
        except ValueError as err:
            raise ParameterError(str(err)) from None
        self.n_beads = f.n_beads
        self.pos = np.ascontiguousarray(np.vstack([beads, tracers]), dtype=np.float64)
        n = len(self.pos)
        self.sig = np.concatenate([np.ones(f.n_beads), np.full(p.n_tracers, p.tracer_diameter)])
        gamma = np.concatenate([f.gamma, np.full(p.n_tracers, p.tracer_gamma)])
        self.dt_over_gamma = p.dt / gamma
        self.noise_amp = np.sqrt(2 * p.kT * p.dt / f.gamma)
        self.fp_share = np.concatenate([f.fp_share(), np.zeros(p.n_tracers)])
        self.excl_start, self.excl = f.exclusions()
        self.excl_start = np.concatenate([self.excl_start,
                                          np.full(p.n_tracers, self.excl_start[-1])])
        self.bonds, self.triplets = f.bonds, f.triplets
        self.kappa, self.psi0 = f.kappa.astype(np.float64), f.psi0.astype(np.float64)
        self.half_box = p.arena_diameter / 2 + 1.5
        reach = engine.WCA_CUT * max(1.0, 0.5 * (1.0 + p.tracer_diameter), p.tracer_diameter)
        side = max(int(2 * self.half_box / (reach + p.skin)), 1)
        self.cell_head = np.empty(side * side, dtype=np.int64)
        self.cell_next = np.empty(n, dtype=np.int64)
        self.scell_head = np.empty(side * side, dtype=np.int64)
        self.scell_next = np.empty(len(self.static), dtype=np.int64)
        self.cells = (self.cell_head, self.cell_next, self.scell_head, self.scell_next)
        engine.sort_static(self.static, self.half_box, self.scell_head, self.scell_next)
        self.capacity = 16 * n + 64
        self._allocate_lists()
        self.force = np.zeros_like(self.pos)
        self.stats = np.zeros(2, dtype=np.int64)
        self.ref_b = self.pos.copy()
        self.ref_t = self.pos.copy()
        self.wall_r2 = (p.arena_diameter / 2) ** 2
        self.step = 0
        self._build()

    def _allocate_lists(self) -> None:
        def lists(count: int) -> tuple[np.ndarray, ...]:
            return (np.zeros(count + 1, dtype=np.int64), np.empty(self.capacity, dtype=np.int64),
                    np.zeros(count + 1, dtype=np.int64), np.empty(self.capacity, dtype=np.int64))

        n = len(self.pos)

        def flags() -> np.ndarray:
            return np.zeros(n, dtype=np.uint8)

        def ints() -> np.ndarray:
            return np.zeros(n, dtype=np.int64)

        live = engine.Live(flags=flags(), members=ints(), moved=flags(), moved_list=ints(),
                           mark=flags(), rows=ints(), near=ints(),
                           counts=np.zeros(4, dtype=np.int64),
                           rstart=np.zeros(n - self.n_beads + 1, dtype=np.int64),
                           rrows=np.empty(self.capacity, dtype=np.int64))
        self.lists = (self.n_beads, lists(self.n_beads), lists(n - self.n_beads), live)

    def _build(self) -> None:
        """Build both Verlet lists from the positions of their last builds (growing if full)."""
        n_beads, bead_lists, tracer_lists, live = self.lists
        for ref, first, last, lists in ((self.ref_t, n_beads, len(self.pos), tracer_lists),
                                        (self.ref_b, 0, n_beads, bead_lists)):
            if not engine.build_neighbours(ref, self.sig, self.static, self.static_sig,
                                           self.excl_start, self.excl, self.params.skin,
                                           self.half_box, first, last, *lists,
                                           *self.cells):  # type: ignore[call-arg]
                self.capacity *= 2
                self._allocate_lists()
                self._build()
                return
        engine.build_reverse(n_beads, len(self.pos), tracer_lists, live.rstart, live.rrows)
        engine.collect_near(n_beads, bead_lists, live)
        engine.live_all(n_beads, len(self.pos), live)

    @property
    def time(self) -> float:
        """Simulated time (τ̃)."""
        return self.step * self.params.dt

    @property
    def beads(self) -> np.ndarray:
        """Bead positions in /chain order (head first), shape (N, 2), σ (a copy)."""
        return self.pos[self.filament.order].copy()

    @property
    def tracers(self) -> np.ndarray:
        """Tracer positions, shape (N_t, 2), σ (a copy)."""
        return self.pos[self.n_beads:].copy()

    def frame_si(self) -> tuple[int, np.ndarray, np.ndarray]:
        """This instant as the bags and topics carry it: the stamp (ns of simulated time,
        τ̃ × ``time_unit_s``), bead positions head first, shape (N, 2), and tracer positions,
        shape (N_t, 2), in metres (σ × ``length_unit_m``)."""
        p = self.params
        return (round(self.time * p.time_unit_s * 1e9), self.beads * p.length_unit_m,
                self.tracers * p.length_unit_m)

    def run(self, n_steps: int) -> None:
        """Advance ``n_steps`` time steps.

        Raises:
            SimulationError: A guard fired; the state is that of the failing step.
        """
        # Positions set from outside; inside the loop only a move can break these.
        bad = np.nonzero(~np.isfinite(self.pos).all(axis=1))[0]
        if len(bad):
            raise SimulationError(self._describe(engine.NONFINITE, int(bad[0])))
        out = np.nonzero((self.pos**2).sum(axis=1) > self.wall_r2)[0]
        if len(out):
            raise SimulationError(self._describe(engine.ESCAPED, int(out[0])))
        done = 0
        while done < n_steps:
            block = min(BLOCK_STEPS, n_steps - done)
            noise = self.noise_rng.standard_normal((block, self.n_beads, 2))
            taken = 0
            while taken < block:
                status, steps, particle = engine.advance(
                    self.pos, self.ref_b, self.ref_t, self.sig, self.dt_over_gamma,
                    self.noise_amp, self.static, self.static_sig, self.excl_start, self.excl,
                    self.bonds, self.params.k_bond, self.triplets, self.kappa, self.psi0,
                    self.fp_share, noise[taken:], self.params.skin, self.half_box,
                    self.wall_r2, self.lists, self.cells, self.force, self.stats)
                if status == engine.LIST_FULL:
                    self.ref_b[:] = self.pos
                    self.ref_t[:] = self.pos
                    self.capacity *= 2
                    self._allocate_lists()
                    self._build()
                    steps += 1
                elif status != engine.OK:
                    self.step += taken + steps
                    raise SimulationError(self._describe(status, particle))
                taken += steps
            self.step += block
            done += block

    def _describe(self, status: int, particle: int) -> str:
        who = (f"bead {particle}" if particle < self.n_beads
               else f"tracer {particle - self.n_beads}")
        x, y = self.pos[particle]
        return (f"step {self.step} (t = {self.time:.4f} τ̃): {who} at ({x:.3g}, {y:.3g}) σ: "
                f"{engine.STATUS_TEXT[status]}")

    def checkpoint(self, path: Path | str) -> None:
        """Save everything a bit-identical resume needs (``.npz``; numpy's rule: a name without
        that suffix gets it). Written to a temporary file beside it and renamed, so a kill
        during the save leaves the previous checkpoint whole."""
        path = Path(path)
        if path.suffix != ".npz":
            path = path.with_name(path.name + ".npz")
        state = json.dumps(self.noise_rng.bit_generator.state)
        tmp = path.with_name(f".{path.name}.tmp")
        try:
            with open(tmp, "wb") as out:
                np.savez(out, pos=self.pos, ref_b=self.ref_b, ref_t=self.ref_t, step=self.step,
                         rng=state, params=json.dumps(self.params.to_dict()))
                out.flush()
                os.fsync(out.fileno())
            os.replace(tmp, path)
        except BaseException:
            tmp.unlink(missing_ok=True)
            raise

    @classmethod
    def resume(cls, path: Path | str) -> Simulation:
        """A simulation continued from a checkpoint written by :meth:`checkpoint`."""
        def refuse(why: object) -> FilamentLabError:
            return FilamentLabError(f"{path}: not a filament-lab checkpoint ({why})")

        try:
            loaded = np.load(Path(path), allow_pickle=False)  # never pickle: a file runs code
            if not isinstance(loaded, np.lib.npyio.NpzFile):
                raise refuse("a single .npy array, not the .npz archive a checkpoint is")
            with loaded as data:
                keys = ("pos", "ref_b", "ref_t", "step", "rng", "params")
                missing = [key for key in keys if key not in data.files]
                if missing:
                    raise refuse(f"no {', '.join(missing)}")
                try:
                    arrays = {key: data[key] for key in keys}
                except ValueError:  # numpy refuses object arrays without pickle
                    raise refuse("it holds pickled Python objects, which a checkpoint never "
                                 "does; not loaded") from None
        except ValueError:  # not .npy/.npz: numpy would suggest allow_pickle, which is unsafe
            raise refuse("not an .npz archive") from None
        except (OSError, EOFError, zipfile.BadZipFile, zlib.error) as err:  # cut or corrupted
            raise refuse(f"unreadable, perhaps cut short: {err}") from None
        try:
            stored = json.loads(str(arrays["params"]))
            if not isinstance(stored, dict):
                raise TypeError(f"its parameters are a {type(stored).__name__}, not a mapping")
            params = SimParams(**stored)
        except (ValueError, KeyError, TypeError, IndexError) as err:
            raise refuse(err) from None
        sim = cls(params)
        for name in ("pos", "ref_b", "ref_t"):
            got, want = arrays[name], getattr(sim, name)
            if got.shape != want.shape or not np.issubdtype(got.dtype, np.floating):
                raise refuse(f"{name} has shape {got.shape} ({got.dtype}) where its parameters "
                             f"give {want.shape}")
            if not np.isfinite(got).all():
                raise refuse(f"{name} holds a position that is not a finite number")
            want[:] = got
        try:
            sim.step = int(arrays["step"])
            if not 0 <= sim.step < 2**62:
                raise ValueError(f"step {sim.step} is negative or past any run")
            sim.noise_rng.bit_generator.state = json.loads(str(arrays["rng"]))
        except (ValueError, TypeError, KeyError, OverflowError) as err:
            raise refuse(f"step or random state: {err}") from None
        sim._build()
        return sim

    def arena(self) -> Arena:
        """The /arena description of this run, in SI units."""
        p = self.params
        length = p.length_unit_m
        return Arena(
            system="sim", arena_diameter_m=p.arena_diameter * length,
            tracer_diameter_m=p.tracer_diameter * length, n_tracers=p.n_tracers,
            bead_diameter_m=length, n_beads=len(self.filament.order),
            contour_length_m=self.filament.contour_length * length,
            extra={**{k: v for k, v in p.to_dict().items()}, "units": {"sigma_m": length,
                   "tau_s": p.time_unit_s}, "code_version": bags_version,
                   "topology_beads": self.filament.n_beads, "engine": "filament-lab numba BD"},
        )


def record(sim: Simulation, bag: BagWriter, *, duration: float,
           checkpoint: Path | None = None, checkpoint_every: int = 0,
           progress: Any = None, write_first: bool = True) -> dict[str, float]:
    """Run for ``duration`` τ̃, writing a frame every ``record_every`` τ̃ (and at the start,
    unless ``write_first`` is false: a continuation whose first frame is already written).

    Returns:
        Timing figures: ``steps``, ``wall_s``, ``steps_per_s``.
    """
    p = sim.params
    every = max(int(round(p.record_every / p.dt)), 1)
    total = int(round(duration / p.dt))
    end = sim.step + total
    start, t0 = sim.step, time.perf_counter()

    def write() -> None:
        stamp, beads, tracers = sim.frame_si()
        bag.write_frame(stamp, tracers_m=tracers, beads_m=beads)

    if write_first and sim.step % every == 0:
        write()
    try:
        while sim.step < end:
            target = min(end, (sim.step // every + 1) * every)
            if checkpoint_every:
                target = min(target, (sim.step // checkpoint_every + 1) * checkpoint_every)
            steps = target - sim.step
            sim.run(steps)
            if progress is not None:
                progress.update(steps)
            if sim.step % every == 0:
                write()
            if checkpoint is not None and checkpoint_every and sim.step % checkpoint_every == 0:
                sim.checkpoint(checkpoint)
    finally:
        if checkpoint is not None:
            sim.checkpoint(checkpoint)
    wall = time.perf_counter() - t0
    return {"steps": sim.step - start, "wall_s": wall, "steps_per_s": (sim.step - start) / wall}
