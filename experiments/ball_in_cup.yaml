# Ball in Cup (paper VI, Fig. 1): a 320-triangle pressure ball squeezes through a rim of 0.9 its radius into a cup
name: ball_in_cup
seed: 1
workspace: {min: [-4, -4, -1], max: [4, 4, 8]}
obstacles:
  # 504 triangles; the opening (rim_radius 0.9) is narrower than the ball (radius 1), the cavity
  # below it (1.3) is wider, so the ball must deform to enter and can re-expand inside.
  - cup: {base_center: [0, 0, 0], outer_radius: 1.45, rim_radius: 0.9, cavity_radius: 1.3,
          height: 2.6, wall: 0.15, segments: 42}
robot:
  shape:
    icosphere: {radius: 1.0, subdivisions: 2}
  start: [0, 0, 5.5]
  goal: [0, 0, 1.2]
  mass: 1.0
  springs: {stiffness: 200.0, damping: 2.0}
  pressure: {nRT: auto}
  limits: {max_strain: 0.5, max_pressure_change: 0.25}
simulation:
  max_steps: 4000
volume:
  method: local_pressure
output:
  frames_every: 10
