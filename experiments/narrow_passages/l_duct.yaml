# L duct: a solid block (x >= -3, z <= 1) and a plate above its left edge split the workspace in
# two; the only way between them is a duct 1.2 x 1.2 through the block that enters its left face
# at z = -3, runs 3 units in +x and turns up to leave its top face. A ball of radius 0.6
# (1.2 across) goes from the left side through the duct to the top side.
name: l_duct
seed: 1
workspace: {min: [-6, -6, -6], max: [6, 6, 6]}
obstacles:
  # The block round the duct (legs: x in [-3, 0.6], z in [-3.6, -2.4]; x in [-0.6, 0.6], z up to 1).
  - box: {min: [-3, -6.5, -6.5], max: [6.5, -0.6, 1]}
  - box: {min: [-3, 0.6, -6.5], max: [6.5, 6.5, 1]}
  - box: {min: [-3, -0.6, -6.5], max: [6.5, 0.6, -3.6]}
  - box: {min: [0.6, -0.6, -3.6], max: [6.5, 0.6, 1]}
  - box: {min: [-3, -0.6, -2.4], max: [-0.6, 0.6, 1]}
  # The plate that closes the way round the block's top left edge.
  - box: {min: [-3.5, -6.5, 0.5], max: [-2.5, 6.5, 6.5]}
robot:
  shape:
    icosphere: {radius: 0.6, subdivisions: 2}
  start: [-5, 0, -3]
  goal: [3, 0, 4]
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
