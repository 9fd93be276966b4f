# Benchmark case constriction (family constriction), written by experiments/benchmark/generate.py:
# narrowest passage radius 0.4976 (grid step 0.05), ellipsoid of width 1.1445 (1.15 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_constriction
seed: 1
workspace: {min: [-2.2, -2.2, -0.5], max: [2.2, 2.2, 7.1]}
obstacles:
  - mesh: constriction.obj
robot:
  shape:
    mesh: ../robots/constriction_ellipsoid.obj
  start: [0, 0, 5.2]
  goal: [0, 0, 1.3]
output:
  frames_every: 20
