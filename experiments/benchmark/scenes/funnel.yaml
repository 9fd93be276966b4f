# Benchmark case funnel (family funnel), written by experiments/benchmark/generate.py:
# narrowest passage radius 0.4976 (grid step 0.05), ball of width 1.2937 (1.30 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_funnel
seed: 1
workspace: {min: [-2.3, -2.3, -0.5], max: [2.3, 2.3, 7.1]}
obstacles:
  - mesh: funnel.obj
robot:
  shape:
    icosphere: {radius: 0.6469, subdivisions: 2}
  start: [0, 0, 5.4]
  goal: [0, 0, 1.3]
output:
  frames_every: 20
