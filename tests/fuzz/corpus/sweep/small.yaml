name: s
base: base.yaml
seeds: [1, 2]
parameters:
  simulation.dt: [0.001, 0.002]
