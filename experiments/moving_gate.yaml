# Moving Gate (docs/moving-obstacles.md): a wall with a 2 x 2 opening that a sliding door closes
# and opens every 6 s (closed until 1.5 s, open from 2.5 s to 4.5 s, closed again at 5.5 s). The
# roadmap is built against the wall alone; the ball reaches the door while it is closed and must
# wait in front of it until the path through the opening is clear at the time it will get there.
name: moving_gate
seed: 1
workspace: {min: [-4, -5, -3], max: [4, 5, 3]}
obstacles:
  - box: {min: [-0.25, -5, -3], max: [0.25, 5, -1]}
  - box: {min: [-0.25, -5, 1], max: [0.25, 5, 3]}
  - box: {min: [-0.25, -5, -1], max: [0.25, -1, 1]}
  - box: {min: [-0.25, 1, -1], max: [0.25, 5, 1]}
  # The door, in front of the opening on the start's side; it slides 2.6 along +y to open.
  - box: {min: [-0.6, -1.3, -1.3], max: [-0.35, 1.3, 1.3]}
    motion:
      period: 6
      keyframes:
        - {t: 0, translation: [0, 0, 0]}
        - {t: 1.5, translation: [0, 0, 0]}
        - {t: 2.5, translation: [0, 2.6, 0]}
        - {t: 4.5, translation: [0, 2.6, 0]}
        - {t: 5.5, translation: [0, 0, 0]}
        - {t: 6, translation: [0, 0, 0]}
robot:
  shape:
    icosphere: {radius: 0.8, subdivisions: 2}
  start: [-2.5, 0, 0]
  goal: [2.5, 0, 0]
output:
  frames_every: 10
