# Does the arena size set τ/t*? The paper's arena is D = 50 σ (.tex line 93); there the short filaments give
# τ/t* = 66–120 against the paper's ≈ 35 (sweeps/fig3). The same filaments (N = 9, 18 at κ = 3)
# in smaller arenas, D = 30 σ and 40 σ, N_t = 600 as in the paper; D = 50 σ is sweeps/fig3.
# Each run goes on until ⟨s⟩(t) has saturated with s_L to 10 %, or to 30 000 τ̃.
# Run from the repository root (about 1 core-hour; the same command continues it):
#   filament-lab sweep sweeps/arena.yaml
preset: paper
duration: 4000
until_plateau:
  max_duration: 30000
  s_L_rel_err: 0.1
checkpoint_every: 1000
out: sweeps/arena
set:
  record_every: 1   # τ̃: fine enough for t* from the centre of mass's ballistic speed
  kappa: 3.0
grid:
  n_beads: [9, 18]
  arena_diameter: [30.0, 40.0]
