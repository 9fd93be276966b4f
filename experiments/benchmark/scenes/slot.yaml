# Benchmark case slot (family slot), written by experiments/benchmark/generate.py:
# narrowest passage radius 0.5000 (grid step 0.05), ball of width 1.2500 (1.25 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_slot
seed: 1
workspace: {min: [0, 0, -0.6], max: [4, 4, 5.4]}
obstacles:
  - mesh: slot.obj
robot:
  shape:
    icosphere: {radius: 0.625, subdivisions: 2}
  start: [2, 2, 4.4]
  goal: [2, 2, 0.4]
output:
  frames_every: 20
