# Bug trap: the start is inside a closed box (12 across, walls 0.5) whose only opening is a square
# duct 2 wide that points 7.5 units inward from the +x wall, so from inside the way out is the
# small mouth of the duct at x = -2. A ball of radius 0.8 (1.6 across) goes out and round to the
# goal. Uniform sampling rarely puts a milestone in the duct that links both ways.
name: bug_trap
seed: 1
workspace: {min: [-14, -14, -14], max: [14, 14, 14]}
obstacles:
  # Shell: -x, -y, +y, -z, +z walls whole; the +x wall round a 2 x 2 hole.
  - box: {min: [-6, -6, -6], max: [-5.5, 6, 6]}
  - box: {min: [-6, -6, -6], max: [6, -5.5, 6]}
  - box: {min: [-6, 5.5, -6], max: [6, 6, 6]}
  - box: {min: [-6, -6, -6], max: [6, 6, -5.5]}
  - box: {min: [-6, -6, 5.5], max: [6, 6, 6]}
  - box: {min: [5.5, -6, -6], max: [6, -1.0, 6]}
  - box: {min: [5.5, 1.0, -6], max: [6, 6, 6]}
  - box: {min: [5.5, -1.0, -6], max: [6, 1.0, -1.0]}
  - box: {min: [5.5, -1.0, 1.0], max: [6, 1.0, 6]}
  # The duct from the hole inward to x = -2, walls 0.25.
  - box: {min: [-2, -1.25, -1.25], max: [5.5, -1.0, 1.25]}
  - box: {min: [-2, 1.0, -1.25], max: [5.5, 1.25, 1.25]}
  - box: {min: [-2, -1.0, -1.25], max: [5.5, 1.0, -1.0]}
  - box: {min: [-2, -1.0, 1.0], max: [5.5, 1.0, 1.25]}
robot:
  shape:
    icosphere: {radius: 0.8, subdivisions: 2}
  start: [-3, 3, 3]
  goal: [10, 0, 0]
  mass: 1.0
  springs: {stiffness: 200.0, damping: 2.0}
  pressure: {nRT: auto}
  limits: {max_strain: 0.5, max_pressure_change: 0.25}
roadmap:
  planner: prm
  milestones: 400
  neighbors: 10
simulation:
  integrator: implicit_euler
  linear_solver: cholmod
  dt: 0.0025
  max_steps: 20000
volume:
  method: local_pressure
output:
  frames_every: 0
