# Benchmark case clutter_wide (family clutter), written by experiments/benchmark/generate.py:
# narrowest passage radius 1.0000 (grid step 0.125), ball_s3 of width 1.2000 (0.60 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_clutter_wide
seed: 1
workspace: {min: [0, 0, -3.1], max: [9, 9, 15.1]}
obstacles:
  - mesh: clutter_wide.obj
robot:
  shape:
    icosphere: {radius: 0.6, subdivisions: 3}
  start: [4.5, 4.5, 14.2]
  goal: [4.5, 4.5, -2.2]
output:
  frames_every: 20
