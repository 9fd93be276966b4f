# Benchmark case elbow_capsule (family elbow), written by experiments/benchmark/generate.py:
# narrowest passage radius 0.5532 (grid step 0.05), capsule_l6 of width 0.6085 (0.55 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_elbow_capsule
seed: 1
workspace: {min: [-1.3, -1.3, -2.8], max: [4.2, 1.3, 2.7]}
obstacles:
  - mesh: elbow_capsule.obj
robot:
  shape:
    cylinder: {radius: 0.3043, length: 1.8255, segments: 24, rings: 27, axis: [0, 0, -1], round_ends: true}
  start: [0, 0, 1]
  goal: [2.5, 0, -1.5]
output:
  frames_every: 20
