# Coulomb friction on the paper's four scenarios (docs/friction.md): static = kinetic = 0, 0.1
# and 0.3, each seed's three runs one after the other so that their timings share the machine.
name: friction_sweep
base: [ball_in_cup.yaml, tunnel.yaml, walls_with_holes.yaml, many_spheres.yaml]
parameters:
  seed: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
  contact.friction.static: [0, 0.1, 0.3]
set:
  output.frames_every: 0
