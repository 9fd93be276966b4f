# Benchmark case bug_trap (family bug_trap), written by experiments/benchmark/generate.py:
# narrowest passage radius 0.4976 (grid step 0.05), ball of width 1.0449 (1.05 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_bug_trap
seed: 1
workspace: {min: [-2.4, -2.4, -0.5], max: [2.4, 2.4, 6.3]}
obstacles:
  - mesh: bug_trap.obj
robot:
  shape:
    icosphere: {radius: 0.5225, subdivisions: 2}
  start: [1, 0, 1.05]
  goal: [1, 0, 5.3]
output:
  frames_every: 20
