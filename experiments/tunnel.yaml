# Tunnel (paper VI, Fig. 7): a flexible closed cylinder wider than the passage goes through the
# Parasol "Z Tunnel": down a 1 x 1 shaft, along a slab one unit high, and down a second shaft,
# bending round both corners. The cylinder is 1.2 across against the passage's 1 (the widest
# ball that passes has radius 0.5), so it cannot pass rigidly.
name: tunnel
seed: 1
workspace: {min: [-4, -3.75, -9], max: [3, 3.25, 9]}
obstacles:
  # 108 triangles; Parasol Lab, BSD-3-Clause (envs/README.md, envs/LICENSE-open-ppl-env)
  - mesh: envs/ZTunnel_env.obj
robot:
  shape:
    cylinder: {radius: 0.6, length: 2.0, segments: 24, rings: 15, axis: [0, 0, 1], round_ends: true}
  start: [0, 0, 8]
  goal: [-2, 0, -8]
  mass: 1.0
  springs: {stiffness: 200.0, damping: 2.0}
  pressure: {nRT: auto}
  limits: {max_strain: 0.5, max_pressure_change: 0.25}
simulation:
  max_steps: 20000
volume:
  method: local_pressure
output:
  frames_every: 25
