name: all_sections
seed: 7
workspace: {min: [-5, -5, -1], max: [5, 5, 8]}
obstacles:
  - mesh: tet.obj
    scale: 1.0
    translate: [0, 0, 0]
    rotate_deg: [0, 0, 90]
  - sphere: {center: [0, 0, 3], radius: 0.5, subdivisions: 3}
  - box: {min: [1, 1, 0], max: [2, 2, 1]}
  - cup: {base_center: [3, 3, 0], rim_radius: 0.9, cavity_radius: 1.3}
robot:
  shape:
    cylinder: {radius: 0.5, length: 3.0, segments: 24, rings: 14, axis: [1, 0, 0]}
  start: [0, 0, 6]
  goal: [0, 0, 1]
  mass: 2.0
  springs: {stiffness: 200.0, damping: 2.0, bending: 0.1}
  pressure: {nRT: auto, bulk_ratio: 4}
  limits: {max_strain: 0.5, max_pressure_change: 0.25}
roadmap: {planner: lazy_prm, milestones: 400, neighbors: 10, clearance_weight: 0.5, max_milestones: 800, shortcut: false}
simulation: {integrator: cvode, linear_solver: klu, dt: 0.005, max_steps: 20000, goal_tolerance: auto, rtol: 1e-4, atol: auto, path_gain: 600, path_damping: auto, lookahead: auto, stall_time: 1.0, max_wall_s: 60}
volume: {method: global_nlopt, tolerance: 0.02, algorithm: ccsaq, xtol_rel: 1e-6, max_iterations: 1000}
contact: {tolerance: auto}
output: {frames_every: 10}
