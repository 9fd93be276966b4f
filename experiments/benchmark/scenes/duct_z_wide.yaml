# Benchmark case duct_z_wide (family duct), written by experiments/benchmark/generate.py:
# narrowest passage radius 1.4500 (grid step 0.125), ellipsoid of width 1.7400 (0.60 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_duct_z_wide
seed: 1
workspace: {min: [0, 0, -4.2], max: [10.5, 6, 11.7]}
obstacles:
  - mesh: duct_z_wide.obj
robot:
  shape:
    mesh: ../robots/duct_z_wide_ellipsoid.obj
  start: [2.625, 3, 9.9]
  goal: [7.875, 3, -2.4]
output:
  frames_every: 20
