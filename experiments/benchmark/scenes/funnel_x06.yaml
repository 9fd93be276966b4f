# Benchmark case funnel_x06 (family funnel), written by experiments/benchmark/generate.py:
# narrowest passage radius 0.2831 (grid step 0.037), ball_s1 of width 0.7360 (1.30 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_funnel_x06
seed: 1
workspace: {min: [-1.38, -1.38, -0.3], max: [1.38, 1.38, 4.26]}
obstacles:
  - mesh: funnel_x06.obj
robot:
  shape:
    icosphere: {radius: 0.368, subdivisions: 1}
  start: [0, 0, 3.24]
  goal: [0, 0, 0.78]
output:
  frames_every: 20
