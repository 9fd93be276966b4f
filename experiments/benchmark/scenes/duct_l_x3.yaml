# Benchmark case duct_l_x3 (family duct), written by experiments/benchmark/generate.py:
# narrowest passage radius 1.4500 (grid step 0.125), capsule_l4 of width 3.1900 (1.10 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_duct_l_x3
seed: 1
workspace: {min: [0, 0, 0], max: [19.2, 9, 21]}
obstacles:
  - mesh: duct_l_x3.obj
robot:
  shape:
    cylinder: {radius: 1.595, length: 6.38, segments: 24, rings: 18, axis: [0, 0, -1], round_ends: true}
  start: [4.2, 4.5, 17.7]
  goal: [14.1, 4.5, 4.5]
output:
  frames_every: 20
