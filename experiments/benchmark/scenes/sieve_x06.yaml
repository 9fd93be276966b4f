# Benchmark case sieve_x06 (family sieve), written by experiments/benchmark/generate.py:
# narrowest passage radius 0.2880 (grid step 0.037), ellipsoid of width 0.6624 (1.15 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_sieve_x06
seed: 1
workspace: {min: [0, 0, -0.36], max: [3, 1.8, 3.24]}
obstacles:
  - mesh: sieve_x06.obj
robot:
  shape:
    mesh: ../robots/sieve_x06_ellipsoid.obj
  start: [1.5, 0.9, 2.64]
  goal: [1.5, 0.9, 0.24]
output:
  frames_every: 20
