# SI Fig. S5: does ⟨s̃⟩_L = s_L / N_t collapse across N_t? N_t = 100 and 250 at two Fig. 3
# points (N = 9 and 18 at κ = 3, which saturate), two seeds each; N_t = 600 is sweeps/fig3.
# The same base as sweeps/fig3.yaml. Run from the repository root (the same command continues
# it; --dry-run gives the core-hours left):
#   filament-lab sweep sweeps/collapse.yaml
preset: paper
duration: 6000
until_plateau:
  max_duration: 30000
  s_L_rel_err: 0.1
checkpoint_every: 1000
out: sweeps/collapse
replicas: 2
set:
  record_every: 1
  kappa: 3.0
grid:
  n_beads: [9, 18]
  n_tracers: [100, 250]
