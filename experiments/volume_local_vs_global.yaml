# Volume preservation on Ball in Cup: local pressure (the paper) against the global NLopt projection at four tolerances (docs/volume.md)
# Both fast NLopt algorithms, three seeds.
# Run: softpath sweep experiments/volume_local_vs_global.yaml --jobs 2
# Table: python3 experiments/plot_sweep.py out/volume_local_vs_global/results.csv --table
# Volume over time: experiments/plot_volume.py out/volume_local_vs_global/runs/<local run> <global run> ...
name: volume_local_vs_global
base: [ball_in_cup.yaml]
seeds: [1, 2, 3]
groups:
  # The local method ignores volume.tolerance and the NLopt keys: one run per seed.
  - volume.method: [local_pressure]
  - volume.method: [global_nlopt]
    volume.algorithm: [auglag_lbfgs, ccsaq]   # slsqp: about a second per projection, left out
    volume.tolerance: [0.005, 0.01, 0.02, 0.05]
set:
  output.frames_every: 10                     # physics.max_volume_error_exact is over the frames
