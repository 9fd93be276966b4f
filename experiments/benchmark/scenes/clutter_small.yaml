# Benchmark case clutter_small (family clutter), written by experiments/benchmark/generate.py:
# narrowest passage radius 0.3620 (grid step 0.044), ball_s1 of width 0.7964 (1.10 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_clutter_small
seed: 1
workspace: {min: [0, 0, -2], max: [2.9, 2.9, 7]}
obstacles:
  - mesh: clutter_small.obj
robot:
  shape:
    icosphere: {radius: 0.3982, subdivisions: 1}
  start: [1.45, 1.45, 6.1]
  goal: [1.45, 1.45, -1.1]
output:
  frames_every: 20
