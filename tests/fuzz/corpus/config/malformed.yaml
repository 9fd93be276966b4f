name: bad
simulation:
  dt: .nan
  integrater: explicit
robot: [1, 2
