# Benchmark case duct_l (family duct), written by experiments/benchmark/generate.py:
# narrowest passage radius 0.5000 (grid step 0.05), capsule of width 1.1500 (1.15 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_duct_l
seed: 1
workspace: {min: [0, 0, 0], max: [6.4, 3, 7]}
obstacles:
  - mesh: duct_l.obj
robot:
  shape:
    cylinder: {radius: 0.575, length: 1.8975, segments: 24, rings: 15, axis: [0, 0, -1], round_ends: true}
  start: [1.4, 1.5, 5.9]
  goal: [4.7, 1.5, 1.5]
output:
  frames_every: 20
