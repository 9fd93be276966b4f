# Benchmark case elbow_tight (family elbow), written by experiments/benchmark/generate.py:
# narrowest passage radius 0.4560 (grid step 0.05), capsule_l4 of width 1.0032 (1.10 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_elbow_tight
seed: 1
workspace: {min: [-1.5, -1.5, -2.75], max: [4.95, 1.5, 3.7]}
obstacles:
  - mesh: elbow_tight.obj
robot:
  shape:
    cylinder: {radius: 0.5016, length: 2.0064, segments: 24, rings: 18, axis: [0, 0, -1], round_ends: true}
  start: [0, 0, 1.75]
  goal: [3, 0, -1.25]
output:
  frames_every: 20
