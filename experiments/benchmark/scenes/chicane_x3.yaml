# Benchmark case chicane_x3 (family chicane), written by experiments/benchmark/generate.py:
# narrowest passage radius 1.4750 (grid step 0.125), ball of width 3.5400 (1.20 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_chicane_x3
seed: 1
workspace: {min: [0, 0, -6.6], max: [9, 7.8, 22.5]}
obstacles:
  - mesh: chicane_x3.obj
robot:
  shape:
    icosphere: {radius: 1.77, subdivisions: 2}
  start: [4.5, 3.9, 19.5]
  goal: [4.5, 3.9, -3.6]
output:
  frames_every: 20
