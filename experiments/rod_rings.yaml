# Rod Rings: an open rod (robot.shape.rod, docs/rods.md) threads the openings of three thin plates
# in turn, led by its tip. Each plate is 0.05 thick and spans the workspace but for a 0.24 x 0.24
# opening, each opening offset from the last so that the rod must bend between them; the rod (radius
# 0.02, length 1) is longer than the plates are apart, so it passes through two openings at once.
# The plates are made of four boxes each (closed parts that touch).
name: rod_rings
seed: 1
workspace: {min: [0, -0.6, -0.6], max: [5, 0.6, 0.6]}
obstacles:
  # plate at x = 1.5, opening 0.24 x 0.24 centred at y = 0.25, z = 0.25
  - box: {min: [1.5, -0.6, -0.6], max: [1.55, 0.6, 0.13]}
  - box: {min: [1.5, -0.6, 0.37], max: [1.55, 0.6, 0.6]}
  - box: {min: [1.5, -0.6, 0.13], max: [1.55, 0.13, 0.37]}
  - box: {min: [1.5, 0.37, 0.13], max: [1.55, 0.6, 0.37]}
  # plate at x = 2.5, opening 0.24 x 0.24 centred at y = -0.25, z = 0.0
  - box: {min: [2.5, -0.6, -0.6], max: [2.55, 0.6, -0.12]}
  - box: {min: [2.5, -0.6, 0.12], max: [2.55, 0.6, 0.6]}
  - box: {min: [2.5, -0.6, -0.12], max: [2.55, -0.37, 0.12]}
  - box: {min: [2.5, -0.13, -0.12], max: [2.55, 0.6, 0.12]}
  # plate at x = 3.5, opening 0.24 x 0.24 centred at y = 0.25, z = -0.25
  - box: {min: [3.5, -0.6, -0.6], max: [3.55, 0.6, -0.37]}
  - box: {min: [3.5, -0.6, -0.13], max: [3.55, 0.6, 0.6]}
  - box: {min: [3.5, -0.6, -0.37], max: [3.55, 0.13, -0.13]}
  - box: {min: [3.5, 0.37, -0.37], max: [3.55, 0.6, -0.13]}
robot:
  shape:
    rod: {length: 1.0, radius: 0.02, segments: 20, axis: [1, 0, 0], stretch_stiffness: 1.0e+4,
          bending_stiffness: 1.0}
  start: [0.6, 0, 0]
  goal: [4.6, 0, 0]
  mass: 1.0
  springs: {damping: 2.0}
roadmap:
  milestones: 2000
  neighbors: 15
simulation:
  max_steps: 20000
output:
  frames_every: 20
