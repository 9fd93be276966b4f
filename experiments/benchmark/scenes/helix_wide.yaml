# Benchmark case helix_wide (family helix), written by experiments/benchmark/generate.py:
# narrowest passage radius 1.4392 (grid step 0.129), ball_s1 of width 1.5832 (0.55 x the passage's diameter). Controller and roadmap keys at their defaults.
name: bench_helix_wide
seed: 1
workspace: {min: [-6.88466, -6.84651, -2.95854], max: [6.92315, 6.8882, 7.7587]}
obstacles:
  - mesh: helix_wide.obj
robot:
  shape:
    icosphere: {radius: 0.7916, subdivisions: 1}
  start: [3.62083, 1.69526, 0.418161]
  goal: [-0.493392, -3.96748, 4.38184]
output:
  frames_every: 20
