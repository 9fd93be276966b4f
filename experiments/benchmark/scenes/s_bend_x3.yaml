# Benchmark case s_bend_x3 (family s_bend), written by experiments/benchmark/generate.py:
# narrowest passage radius 1.3528 (grid step 0.121), peanut of width 3.2467 (1.20 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_s_bend_x3
seed: 1
workspace: {min: [-5.77083, -5.25, -6.15], max: [5.77083, 5.25, 25.35]}
obstacles:
  - mesh: s_bend_x3.obj
robot:
  shape:
    mesh: ../robots/s_bend_x3_peanut.obj
  start: [0, 0, -0.9]
  goal: [-5.8783e-16, 0, 20.1]
output:
  frames_every: 20
