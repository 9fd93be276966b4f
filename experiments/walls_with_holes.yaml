# Walls with Holes (paper VI, Fig. 6): a flexible closed cylinder wider than every opening crosses
# the Parasol "Serial Walls" benchmark: four walls, each with one 1 x 1 opening in a different
# place. The cylinder (radius 0.6, 1.2 across) is wider than the openings (1 across; the widest
# ball that passes has radius 0.475), so no rigid motion gets it through.
name: walls_with_holes
seed: 1
workspace: {min: [0, 0, -4.5], max: [4, 4, 13.5]}
obstacles:
  # 216 triangles; Parasol Lab, BSD-3-Clause (envs/README.md, envs/LICENSE-open-ppl-env)
  - mesh: envs/SerialWalls_env.obj
robot:
  shape:
    cylinder: {radius: 0.6, length: 2.0, segments: 24, rings: 15, axis: [0, 0, 1], round_ends: true}
  start: [1.5, 2, -2.5]
  goal: [1.5, 2, 12]
  mass: 1.0
  springs: {stiffness: 200.0, damping: 2.0}
  pressure: {nRT: auto}
  limits: {max_strain: 0.5, max_pressure_change: 0.25}
simulation:
  max_steps: 20000
volume:
  method: local_pressure
output:
  frames_every: 10
