# Benchmark case bug_trap_funnel_rev (family bug_trap_funnel), written by experiments/benchmark/generate.py:
# narrowest passage radius 0.5677 (grid step 0.068), peanut of width 1.2489 (1.10 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_bug_trap_funnel_rev
seed: 1
workspace: {min: [-8.25, -8.25, -0.25], max: [8.25, 8.25, 13.5]}
obstacles:
  - mesh: bug_trap_funnel_rev.obj
robot:
  shape:
    mesh: ../robots/bug_trap_funnel_rev_peanut.obj
  start: [0, 0, 12]
  goal: [4.5, 0, 2]
output:
  frames_every: 20
