# The filament's motion at the Fig. 3 points, finely sampled: t* under its three readings
# (the paper's wall-to-wall passage, D over the ballistic speed, D over the speed along the
# contour) and the sweep width W under the paper's three windows (ℓ_c travelled, the crossing,
# an interval t*; sweeps/make_kinematics.py). Each run is the first 1 000 τ̃ of the Fig. 3 run
# of the same seed (the same seed gives the same trajectory), with frames every 0.5 τ̃.
# Run from the repository root (about 1 core-hour; the same command continues it):
#   filament-lab sweep sweeps/kinematics.yaml && python sweeps/make_kinematics.py
preset: paper
duration: 1000
checkpoint_every: 500
out: sweeps/kinematics
replicas: 3
set:
  record_every: 0.5
grid:
  n_beads: [9, 18, 28, 37]
  kappa: [0.1, 3.0, 10.0]
