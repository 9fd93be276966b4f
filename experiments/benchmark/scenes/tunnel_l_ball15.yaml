# Benchmark case tunnel_l_ball15 (family tunnel_l), written by experiments/benchmark/generate.py:
# narrowest passage radius 2.4880 (grid step 0.208), ball of width 2.9856 (0.60 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_tunnel_l_ball15
seed: 1
workspace: {min: [0, 0, 0], max: [27.5, 15, 30]}
obstacles:
  - mesh: tunnel_l_ball15.obj
robot:
  shape:
    icosphere: {radius: 1.4928, subdivisions: 2}
  start: [7.5, 7.5, 24.5]
  goal: [20.75, 7.5, 7.5]
output:
  frames_every: 20
