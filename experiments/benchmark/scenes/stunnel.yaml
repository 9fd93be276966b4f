# Benchmark case stunnel (family parasol), written by experiments/benchmark/generate.py:
# narrowest passage radius 0.4786 (grid step 0.05), ellipsoid of width 1.0529 (1.10 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_stunnel
seed: 1
workspace: {min: [-3.5, -2.9, -7.2], max: [3.5, 2.15, 7.2]}
obstacles:
  - mesh: ../../envs/STunnel_env.obj
robot:
  shape:
    mesh: ../robots/stunnel_ellipsoid.obj
  start: [0, 0, 6]
  goal: [0, 0, -6]
output:
  frames_every: 20
