# Many Spheres (paper VI, Fig. 5): a 320-triangle pressure ball crosses from one corner of the
# space to the opposite one through a screen of ten rigid spheres of different sizes (320
# triangles each, 3200 in all). The spheres leave no gap as wide as the ball: between four
# neighbours the free opening has a radius of about 0.75 to 0.9 of the ball's, and the
# roadmap, pruned where the ball cannot squeeze through, finds one it can.
name: many_spheres
seed: 1
workspace: {min: [-4.5, -3.4, -3.4], max: [4.5, 3.4, 3.4]}
obstacles:
  - sphere: {center: [0.0, -2.7, -2.7], radius: 1.10, subdivisions: 2}
  - sphere: {center: [0.1, 0.0, -2.7], radius: 1.20, subdivisions: 2}
  - sphere: {center: [-0.1, 2.7, -2.7], radius: 1.05, subdivisions: 2}
  - sphere: {center: [0.1, -2.7, 0.0], radius: 1.15, subdivisions: 2}
  - sphere: {center: [0.0, 0.0, 0.0], radius: 1.00, subdivisions: 2}
  - sphere: {center: [-0.1, 2.7, 0.0], radius: 1.25, subdivisions: 2}
  - sphere: {center: [0.0, -2.7, 2.7], radius: 1.20, subdivisions: 2}
  - sphere: {center: [-0.1, 0.0, 2.7], radius: 1.10, subdivisions: 2}
  - sphere: {center: [0.1, 2.7, 2.7], radius: 1.15, subdivisions: 2}
  - sphere: {center: [-2.3, -1.0, 1.2], radius: 0.80, subdivisions: 2}
robot:
  shape:
    icosphere: {radius: 1.0, subdivisions: 2}
  start: [-3.4, -2.3, -2.3]
  goal: [3.4, 2.3, 2.3]
  mass: 1.0
  springs: {stiffness: 200.0, damping: 2.0}
  pressure: {nRT: auto}
  limits: {max_strain: 0.5, max_pressure_change: 0.25}
simulation:
  max_steps: 20000
volume:
  method: local_pressure
output:
  frames_every: 10
