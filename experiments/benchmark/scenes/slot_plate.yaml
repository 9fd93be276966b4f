# Benchmark case slot_plate (family slot_plate), written by experiments/benchmark/generate.py:
# narrowest passage radius 0.4500 (grid step 0.05), ball_s3 of width 0.9900 (1.10 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_slot_plate
seed: 1
workspace: {min: [0, 0, 0], max: [48, 48, 6.4]}
obstacles:
  - mesh: slot_plate.obj
robot:
  shape:
    icosphere: {radius: 0.495, subdivisions: 3}
  start: [27, 21, 5.9]
  goal: [33, 21, 0.5]
output:
  frames_every: 20
