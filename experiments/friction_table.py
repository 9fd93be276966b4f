#!/usr/bin/python3
"""Summarises a friction sweep (experiments/friction_sweep.yaml) as docs/friction.md's table.

  friction_table.py RESULTS_CSV

One row per scenario and friction coefficient over the seeds: runs that reached the goal, the
median (and worst) peak strain and volume error, steps, replans, factorisations, and the median
over the seeds of each run's simulation time over the frictionless run of the same seed (the
sweep runs a seed's three coefficients one after the other, so the ratio shares the machine).
"""
import csv
import statistics
import sys
from collections import defaultdict


def main():
    rows = list(csv.DictReader(open(sys.argv[1])))
    runs = defaultdict(dict)
    for r in rows:
        scene = r["run_id"].split("__")[0] if "run_id" in r else r["id"].split("__")[0]
        runs[scene][(float(r["contact.friction.static"]), int(r["seed"]))] = r
    print("| scenario | μ | goal | max strain | max volume error | steps | replans | "
          "factorisations | simulation time / μ = 0 |")
    print("|---|---|---|---|---|---|---|---|---|")
    for scene, by in runs.items():
        seeds = sorted({s for _, s in by})
        for mu in sorted({m for m, _ in by}):
            rs = [by[(mu, s)] for s in seeds if (mu, s) in by]
            med = lambda k: statistics.median(float(r[k]) for r in rs)
            worst = lambda k: max(float(r[k]) for r in rs)
            goal = sum(r["success"] in ("true", "True", "1") for r in rs)
            ratio = statistics.median(
                float(by[(mu, s)]["timing.simulation_s"]) / float(by[(0.0, s)]["timing.simulation_s"])
                for s in seeds if (mu, s) in by and (0.0, s) in by)
            print(f"| {scene} | {mu:g} | {goal}/{len(rs)} | {med('physics.max_strain'):.3f} "
                  f"({worst('physics.max_strain'):.3f}) | {med('physics.max_volume_error'):.4f} "
                  f"({worst('physics.max_volume_error'):.4f}) | {med('timing.steps'):.0f} "
                  f"({worst('timing.steps'):.0f}) | {med('path.replans'):.0f} ({worst('path.replans'):.0f}) | "
                  f"{med('timing.factorizations'):.0f} | {ratio:.2f} |")


if __name__ == "__main__":
    main()
