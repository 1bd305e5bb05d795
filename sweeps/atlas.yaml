# The paper's robot design atlas in the simulator (issue "Design search"): every atlas_*
# preset at robot scale (N_t = 120, D = 1.2 m / 4.5 cm bots, 9 re-injectors), three seeds
# each, to the plateau of ⟨s⟩(t) with s_L to 10 %, or to 30 000 τ̃. Each run's preset is its
# base (sim_node/filament_lab_sim/presets.py); the seed draws the tracer layout and the start.
#   filament-lab sweep sweeps/atlas.yaml        (the same command continues it)
preset: atlas_linear
duration: 3000
until_plateau:
  max_duration: 30000
  s_L_rel_err: 0.1
checkpoint_every: 1000
out: sweeps/atlas
replicas: 3
set:
  record_every: 1   # τ̃: fine enough for t* from the centre of mass's passages
grid:
  preset: [atlas_linear, atlas_split_tail, atlas_starfish, atlas_snake_slow,
           atlas_snake_heavy, atlas_scoop]
