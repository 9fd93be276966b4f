# The goal sealed inside a closed box of six overlapping walls: no path exists.
name: sealed_goal
seed: 3
workspace: {min: [-4, -4, -4], max: [4, 4, 4]}
obstacles:
  - box: {min: [-1.5, -1.5, -1.5], max: [1.5, 1.5, -1.2]}
  - box: {min: [-1.5, -1.5, 1.2], max: [1.5, 1.5, 1.5]}
  - box: {min: [-1.5, -1.5, -1.5], max: [-1.2, 1.5, 1.5]}
  - box: {min: [1.2, -1.5, -1.5], max: [1.5, 1.5, 1.5]}
  - box: {min: [-1.5, -1.5, -1.5], max: [1.5, -1.2, 1.5]}
  - box: {min: [-1.5, 1.2, -1.5], max: [1.5, 1.5, 1.5]}
robot:
  shape:
    icosphere: {radius: 0.5, subdivisions: 1}
  start: [0, 0, 3]
  goal: [0, 0, 0]
roadmap:
  milestones: 100
  max_milestones: 300
simulation:
  max_steps: 200
