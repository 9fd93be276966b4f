# Benchmark case elbow_capsule_x5 (family elbow), written by experiments/benchmark/generate.py:
# narrowest passage radius 2.7409 (grid step 0.245), capsule_l6 of width 3.0150 (0.55 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_elbow_capsule_x5
seed: 1
workspace: {min: [-6.5, -6.5, -14], max: [21, 6.5, 13.5]}
obstacles:
  - mesh: elbow_capsule_x5.obj
robot:
  shape:
    cylinder: {radius: 1.5075, length: 9.0449, segments: 24, rings: 27, axis: [0, 0, -1], round_ends: true}
  start: [0, 0, 5]
  goal: [12.5, 0, -7.5]
output:
  frames_every: 20
