# Tree regrowth: a wall with a 0.7 x 0.7 hole on the straight line from start to goal and a gap
# 3 wide at its end. A ball of radius 0.8 cannot squeeze through the hole within its limits and
# passes the gap rigidly. The first tree (BIT*) goes through the hole; the link is pruned, which
# leaves the tree no path, and a new tree grown from the last valid milestone, away from where
# the robot failed, reaches the goal through the gap (path.regrowths in result.json).
name: tree_regrowth
seed: 1
workspace: {min: [-4, -5, -3], max: [4, 6, 3]}
obstacles:
  - box: {min: [-0.25, -5, -3], max: [0.25, 3, -0.35]}
  - box: {min: [-0.25, -5, 0.35], max: [0.25, 3, 3]}
  - box: {min: [-0.25, -5, -0.4], max: [0.25, -0.35, 0.4]}
  - box: {min: [-0.25, 0.35, -0.4], max: [0.25, 3, 0.4]}
robot:
  shape:
    icosphere: {radius: 0.8, subdivisions: 2}
  start: [-2.5, 0, 0]
  goal: [2.5, 0, 0]
roadmap:
  planner: bit_star
output:
  frames_every: 20
