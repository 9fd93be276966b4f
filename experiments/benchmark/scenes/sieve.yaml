# Benchmark case sieve (family sieve), written by experiments/benchmark/generate.py:
# narrowest passage radius 0.5000 (grid step 0.05), ellipsoid of width 0.9000 (0.90 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_sieve
seed: 1
workspace: {min: [0, 0, -0.6], max: [5, 3, 5.4]}
obstacles:
  - mesh: sieve.obj
robot:
  shape:
    mesh: ../robots/sieve_ellipsoid.obj
  start: [2.5, 1.5, 4.4]
  goal: [2.5, 1.5, 0.4]
output:
  frames_every: 20
