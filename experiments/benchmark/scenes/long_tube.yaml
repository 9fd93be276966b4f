# Benchmark case long_tube (family long_tube), written by experiments/benchmark/generate.py:
# narrowest passage radius 0.3507 (grid step 0.048), ball_s1 of width 0.7364 (1.05 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_long_tube
seed: 1
workspace: {min: [-0.932717, -1.21916, -1.20493], max: [8.17482, 5.22456, 7.02699]}
obstacles:
  - mesh: long_tube.obj
robot:
  shape:
    icosphere: {radius: 0.3682, subdivisions: 1}
  start: [0.536191, 0.06178, 0.26173]
  goal: [6.68415, 3.85821, 5.51008]
output:
  frames_every: 20
