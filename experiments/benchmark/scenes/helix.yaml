# Benchmark case helix (family helix), written by experiments/benchmark/generate.py:
# narrowest passage radius 0.4830 (grid step 0.05), peanut of width 0.7728 (0.80 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_helix
seed: 1
workspace: {min: [-2.69394, -2.68129, -1.23686], max: [2.70624, 2.67331, 3.15543]}
obstacles:
  - mesh: helix.obj
robot:
  shape:
    mesh: ../robots/helix_peanut.obj
  start: [1.25059, 0.822614, 0.22224]
  goal: [-0.395898, -1.44359, 1.69776]
output:
  frames_every: 20
