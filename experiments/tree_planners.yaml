# Tree planners against PRM: rrt, rrt_connect, rrt_star and bit_star on Ball in Cup, two narrow-passage scenes and the regrowth scene, ten seeds (docs/planners.md)
# Run: softpath sweep experiments/tree_planners.yaml --jobs 2
# Table: python3 experiments/plot_sweep.py out/tree_planners/results.csv --table
name: tree_planners
base: [ball_in_cup.yaml, narrow_passages/plate_hole.yaml, narrow_passages/bug_trap.yaml, tree_regrowth.yaml]
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
parameters:
  roadmap.planner: [prm, rrt, rrt_connect, rrt_star, bit_star]
set:
  output.frames_every: 0
