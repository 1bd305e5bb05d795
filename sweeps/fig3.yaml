# The paper's Fig. 3 from the simulator: ⟨s̃⟩_L = s_L / N_t against ℓ_p/ℓ_c for the four
# filament lengths of the paper, at its N_t = 600 and D = 50 σ. κ is chosen from
# sweeps/calibration (ℓ_p/ℓ_c from 0.05 at N = 37, κ = 0.1 to 2 at N = 9, κ = 10).
# Each run goes on until ⟨s⟩(t) has saturated with s_L to 10 %, or to 30 000 τ̃. Three seeds
# per point, each its own tracer layout and filament start (the seed draws both).
# Run from the repository root (the same command continues it; --dry-run gives the
# core-hours left), then keep what the bags alone know:
#   filament-lab sweep sweeps/fig3.yaml
#   python sweeps/rereport.py sweeps/fig3 && python sweeps/make_readings.py sweeps/kinematics sweeps/fig3
preset: paper
duration: 6000
until_plateau:
  max_duration: 30000
  s_L_rel_err: 0.1
checkpoint_every: 1000
out: sweeps/fig3
replicas: 3   # seeds 0, 1, 2: each draws its own tracer layout and filament start
set:
  record_every: 1   # τ̃: fine enough for t* from the centre of mass's ballistic speed
grid:
  n_beads: [9, 18, 28, 37]
  kappa: [0.1, 3.0, 10.0]
