# Large robot through a wall: a 10 580-triangle bumpy peanut, read from a file, squeezes through a square hole narrower than its waist
# The robot is experiments/robots/bumpy_peanut.obj, written by
#   python3 experiments/robots/generate_robot.py --out experiments/robots/bumpy_peanut.obj
# (a geodesic sphere of 20 * 23^2 faces displaced radially: poles 1.4, waist 0.6, smooth bumps;
# 2.80 long, 1.42 across its lobes, 1.13 across its waist, 7 % below its convex hull's volume).
# The hole is 1.15 x 1.15: narrower than every cross-section of the robot, so no rigid motion
# passes it. Controller, roadmap and solver keys are left at their defaults (docs/large-robots.md).
name: large_robot_passage
seed: 1
workspace: {min: [-3, -3, -3.5], max: [3, 3, 4]}
obstacles:
  # A wall 0.25 thick across the whole workspace, as four boxes around the hole.
  - box: {min: [-3, -3, 0], max: [-0.575, 3, 0.25]}
  - box: {min: [0.575, -3, 0], max: [3, 3, 0.25]}
  - box: {min: [-0.575, -3, 0], max: [0.575, -0.575, 0.25]}
  - box: {min: [-0.575, 0.575, 0], max: [0.575, 3, 0.25]}
robot:
  shape:
    mesh: robots/bumpy_peanut.obj
  start: [0, 0, -2]
  goal: [0, 0, 2.3]
  mass: 1.0
  springs: {stiffness: 200.0, damping: 2.0}
  pressure: {nRT: auto}
  limits: {max_strain: 0.5, max_pressure_change: 0.25}
simulation:
  max_steps: 4000
volume:
  method: local_pressure
output:
  frames_every: 20
