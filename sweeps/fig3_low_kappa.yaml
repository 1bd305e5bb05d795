# The paper's lowest stiffness, κ = 0.01 (.tex line 91), at the four Fig. 3 lengths, three
# seeds each; the same base as sweeps/fig3.yaml, so that figures can take both folders.
# Run from the repository root (the same command continues it):
#   filament-lab sweep sweeps/fig3_low_kappa.yaml
preset: paper
duration: 6000
until_plateau:
  max_duration: 30000
  s_L_rel_err: 0.1
checkpoint_every: 1000
out: sweeps/fig3_low_kappa
replicas: 3
set:
  record_every: 1
grid:
  n_beads: [9, 18, 28, 37]
  kappa: [0.01]
