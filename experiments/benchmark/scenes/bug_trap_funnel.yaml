# Benchmark case bug_trap_funnel (family bug_trap_funnel), written by experiments/benchmark/generate.py:
# narrowest passage radius 1.1353 (grid step 0.136), ball of width 2.3842 (1.05 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_bug_trap_funnel
seed: 1
workspace: {min: [-16.5, -16.5, -0.5], max: [16.5, 16.5, 27]}
obstacles:
  - mesh: bug_trap_funnel.obj
robot:
  shape:
    icosphere: {radius: 1.1921, subdivisions: 2}
  start: [9, 0, 4]
  goal: [0, 0, 24]
output:
  frames_every: 20
