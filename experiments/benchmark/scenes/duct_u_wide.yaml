# Benchmark case duct_u_wide (family duct), written by experiments/benchmark/generate.py:
# narrowest passage radius 0.9780 (grid step 0.083), capsule_l4 of width 1.1736 (0.60 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_duct_u_wide
seed: 1
workspace: {min: [0, 0, 0], max: [12.8, 6, 14.2]}
obstacles:
  - mesh: duct_u_wide.obj
robot:
  shape:
    cylinder: {radius: 0.5868, length: 2.3472, segments: 24, rings: 18, axis: [0, 0, -1], round_ends: true}
  start: [2.8, 3, 12]
  goal: [9.4, 3, 6.2]
output:
  frames_every: 20
