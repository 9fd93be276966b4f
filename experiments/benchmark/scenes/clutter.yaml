# Benchmark case clutter (family clutter), written by experiments/benchmark/generate.py:
# narrowest passage radius 0.4500 (grid step 0.05), capsule of width 0.7650 (0.85 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_clutter
seed: 1
workspace: {min: [0, 0, -2], max: [3.6, 3.6, 8]}
obstacles:
  - mesh: clutter.obj
robot:
  shape:
    cylinder: {radius: 0.3825, length: 1.2622, segments: 24, rings: 15, axis: [0, 0, -1], round_ends: true}
  start: [1.8, 1.8, 7.1]
  goal: [1.8, 1.8, -1.1]
output:
  frames_every: 20
