# Benchmark case chicane (family chicane), written by experiments/benchmark/generate.py:
# narrowest passage radius 0.5000 (grid step 0.05), ball of width 1.2000 (1.20 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_chicane
seed: 1
workspace: {min: [0, 0, -2.2], max: [3, 2.6, 7.5]}
obstacles:
  - mesh: chicane.obj
robot:
  shape:
    icosphere: {radius: 0.6, subdivisions: 2}
  start: [1.5, 1.3, 6.5]
  goal: [1.5, 1.3, -1.2]
output:
  frames_every: 20
