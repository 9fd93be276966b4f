# Benchmark case s_bend (family s_bend), written by experiments/benchmark/generate.py:
# narrowest passage radius 0.4486 (grid step 0.05), peanut of width 1.0767 (1.20 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_s_bend
seed: 1
workspace: {min: [-1.92361, -1.75, -2.05], max: [1.92361, 1.75, 8.45]}
obstacles:
  - mesh: s_bend.obj
robot:
  shape:
    mesh: ../robots/s_bend_peanut.obj
  start: [0, 0, -0.3]
  goal: [-1.95943e-16, 0, 6.7]
output:
  frames_every: 20
