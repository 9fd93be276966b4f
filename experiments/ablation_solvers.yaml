# Solver ablation on Ball in Cup: integrator x linear solver x dt x spring stiffness, two seeds (docs/ablation.md)
# Run: softpath sweep experiments/ablation_solvers.yaml --jobs 2; plot: python3 experiments/plot_sweep.py out/ablation_solvers/results.csv
name: ablation_solvers
base: [ball_in_cup.yaml]
seeds: [1, 2]
groups:
  # The explicit integrator solves no linear system: its group has no linear_solver, so no run
  # repeats with a solver it ignores. Its dt stays near its stability limit (about 0.0022 at
  # stiffness 200, a third of that at 2000; result.json's resolved.explicit_dt_limit).
  - simulation.integrator: [explicit]
    simulation.dt: [0.0005, 0.001]
  - simulation.integrator: [implicit_euler]
    simulation.linear_solver: [cholmod, ldlt, cg]
    simulation.dt: [0.001, 0.0025, 0.005]
  # CVODE (BDF, error-controlled) through the CHOLMOD reduction and through KLU on the full system.
  - simulation.integrator: [cvode]
    simulation.linear_solver: [cholmod, klu]
    simulation.dt: [0.0025, 0.005]
parameters:
  robot.springs.stiffness: [200, 2000]
set:
  output.frames_every: 0
