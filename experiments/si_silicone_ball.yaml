# SI Silicone Ball (docs/materials.md): a silicone ball 4 cm across (radius 0.02 m) is pushed
# through a square hole 3 cm wide in a 5 mm wall. Everything is in metres, kilograms and seconds;
# the skin is Ecoflex 00-30 from its datasheet (robot.material.preset: Young's modulus 69 kPa,
# density 1070 kg/m^3, a 1 mm wall), and the mass is the skin's (robot.mass: auto, density x
# thickness x area, about 5 g). softpath has no gravity: the path force drives the ball.
name: si_silicone_ball
seed: 1
workspace: {min: [-0.1, -0.1, -0.1], max: [0.1, 0.1, 0.1]}
obstacles:
  # The wall x in [-0.0025, 0.0025] spans the workspace; the hole is y, z in [-0.015, 0.015].
  - box: {min: [-0.0025, -0.1, -0.1], max: [0.0025, 0.1, -0.015]}
  - box: {min: [-0.0025, -0.1, 0.015], max: [0.0025, 0.1, 0.1]}
  - box: {min: [-0.0025, -0.1, -0.015], max: [0.0025, -0.015, 0.015]}
  - box: {min: [-0.0025, 0.015, -0.015], max: [0.0025, 0.1, 0.015]}
robot:
  shape:
    icosphere: {radius: 0.02, subdivisions: 2}
  start: [-0.05, 0, 0]
  goal: [0.05, 0, 0]
  mass: auto
  material: {preset: ecoflex_00_30}
output:
  frames_every: 10
