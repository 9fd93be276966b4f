# Benchmark case tunnel_l_ball10 (family tunnel_l), written by experiments/benchmark/generate.py:
# narrowest passage radius 2.4880 (grid step 0.208), ball of width 1.9904 (0.40 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_tunnel_l_ball10
seed: 1
workspace: {min: [0, 0, 0], max: [27.5, 15, 30]}
obstacles:
  - mesh: tunnel_l_ball10.obj
robot:
  shape:
    icosphere: {radius: 0.9952, subdivisions: 2}
  start: [7.5, 7.5, 24.5]
  goal: [20.75, 7.5, 7.5]
output:
  frames_every: 20
