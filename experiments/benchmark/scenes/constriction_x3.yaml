# Benchmark case constriction_x3 (family constriction), written by experiments/benchmark/generate.py:
# narrowest passage radius 1.4534 (grid step 0.124), ellipsoid of width 3.3428 (1.15 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_constriction_x3
seed: 1
workspace: {min: [-6.6, -6.6, -1.5], max: [6.6, 6.6, 21.3]}
obstacles:
  - mesh: constriction_x3.obj
robot:
  shape:
    mesh: ../robots/constriction_x3_ellipsoid.obj
  start: [0, 0, 15.6]
  goal: [0, 0, 3.9]
output:
  frames_every: 20
