# Benchmark case duct_u (family duct), written by experiments/benchmark/generate.py:
# narrowest passage radius 0.5000 (grid step 0.05), capsule of width 0.9000 (0.90 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_duct_u
seed: 1
workspace: {min: [0, 0, 0], max: [6.4, 3, 7.1]}
obstacles:
  - mesh: duct_u.obj
robot:
  shape:
    cylinder: {radius: 0.45, length: 1.485, segments: 24, rings: 15, axis: [0, 0, -1], round_ends: true}
  start: [1.4, 1.5, 6]
  goal: [4.7, 1.5, 3.1]
output:
  frames_every: 20
