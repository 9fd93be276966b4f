# Benchmark case duct_z (family duct), written by experiments/benchmark/generate.py:
# narrowest passage radius 0.5000 (grid step 0.05), peanut of width 1.1000 (1.10 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_duct_z
seed: 1
workspace: {min: [0, 0, -2.5], max: [6, 3, 6.5]}
obstacles:
  - mesh: duct_z.obj
robot:
  shape:
    mesh: ../robots/duct_z_peanut.obj
  start: [1.5, 1.5, 5.4]
  goal: [4.5, 1.5, -1.4]
output:
  frames_every: 20
