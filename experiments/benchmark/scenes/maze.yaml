# Benchmark case maze (family maze), written by experiments/benchmark/generate.py:
# narrowest passage radius 0.5000 (grid step 0.05), ball of width 0.8500 (0.85 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_maze
seed: 1
workspace: {min: [0, 0, -2.3], max: [4, 2.75, 5.45]}
obstacles:
  - mesh: maze.obj
robot:
  shape:
    icosphere: {radius: 0.425, subdivisions: 2}
  start: [0.75, 0.75, 4.45]
  goal: [0.75, 2, -1.3]
output:
  frames_every: 20
