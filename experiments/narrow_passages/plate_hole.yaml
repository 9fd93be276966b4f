# A thin plate (0.2 thick) across the whole workspace with one 1 x 1 hole off its centre;
# a ball of radius 0.6 (1.2 across) squeezes from below the plate through the hole to above it.
name: plate_hole
seed: 1
workspace: {min: [-6, -6, -6], max: [6, 6, 6]}
obstacles:
  # The plate at z in [-0.1, 0.1] round the hole x in [1.5, 2.5], y in [-2.5, -1.5].
  - box: {min: [-6.5, -6.5, -0.1], max: [1.5, 6.5, 0.1]}
  - box: {min: [2.5, -6.5, -0.1], max: [6.5, 6.5, 0.1]}
  - box: {min: [1.5, -6.5, -0.1], max: [2.5, -2.5, 0.1]}
  - box: {min: [1.5, -1.5, -0.1], max: [2.5, 6.5, 0.1]}
robot:
  shape:
    icosphere: {radius: 0.6, subdivisions: 2}
  start: [-3, 3, -3]
  goal: [-3, 3, 3]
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
