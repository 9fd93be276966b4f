name: g
base: [base.yaml]
groups:
  - simulation.integrator: [explicit]
    simulation.dt: [0.0005]
  - simulation.integrator: [implicit_euler]
    simulation.linear_solver: [cholmod, cg]
set: {output.frames_every: 5}
exclude:
  - {simulation.linear_solver: cg}
