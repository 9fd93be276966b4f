# Benchmark case maze_3x3 (family maze), written by experiments/benchmark/generate.py:
# narrowest passage radius 0.3290 (grid step 0.044), peanut of width 0.7238 (1.10 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_maze_3x3
seed: 1
workspace: {min: [0, 0, -1.61], max: [2.8, 2.8, 3.535]}
obstacles:
  - mesh: maze_3x3.obj
robot:
  shape:
    mesh: ../robots/maze_3x3_peanut.obj
  start: [0.525, 0.525, 2.835]
  goal: [0.525, 2.275, -0.91]
output:
  frames_every: 20
