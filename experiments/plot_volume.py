#!/usr/bin/python3
"""Volume error over time of Ball in Cup runs (docs/volume.md): (V - V0) / V0 from each run's
log.csv (`volume` against `t`, V0 the first row's volume), all runs on one chart, with the band
+-eps of every global_nlopt run as dashed lines in its colour. Each run is labelled from its
result.json (volume.method, and tolerance and algorithm for global_nlopt).

Usage:
  plot_volume.py RUN_DIR [RUN_DIR ...] [--out FILE.png] [--title TEXT]

A RUN_DIR is the output folder of `softpath run` (or of one sweep run); the PNG goes to
volume_error.png in the current folder unless --out is given. Needs matplotlib (Debian:
apt-get install python3-matplotlib, for /usr/bin/python3).
"""
import argparse
import csv
import json
import os
import sys


def load_run(run_dir):
    with open(os.path.join(run_dir, "log.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{run_dir}/log.csv has no rows")
    v0 = float(rows[0]["volume"])
    t = [float(r["t"]) for r in rows]
    err = [float(r["volume"]) / v0 - 1.0 for r in rows]
    label, eps = os.path.basename(os.path.normpath(run_dir)), None
    result_path = os.path.join(run_dir, "result.json")
    if os.path.exists(result_path):
        with open(result_path) as f:
            result = json.load(f)
        vol = result["config"]["volume"]
        if vol["method"] == "global_nlopt":
            eps = vol["tolerance"]
            label = f"global_nlopt ({vol['algorithm']}), eps = {eps:g}"
        else:
            label = vol["method"]
        if not result.get("success", False):
            label += f" [{result.get('stopped', 'failed')}]"
    return t, err, label, eps


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="run output folders holding log.csv (and result.json)")
    ap.add_argument("--out", default="volume_error.png", help="PNG to write")
    ap.add_argument("--title", default="Ball in Cup: volume error over time")
    args = ap.parse_args(argv)
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        sys.exit("plot_volume.py needs matplotlib: apt-get install python3-matplotlib (run with /usr/bin/python3)")
    try:
        runs = [load_run(r) for r in args.runs]
    except (OSError, ValueError, KeyError) as e:
        sys.exit(f"plot_volume.py: {e}")

    fig, ax = plt.subplots(figsize=(7.5, 4.2), dpi=100)
    for k, (t, err, label, eps) in enumerate(runs):
        colour = f"C{k % 10}"
        ax.plot(t, [100 * e for e in err], color=colour, lw=1.4, label=label)
        if eps is not None:
            for sign in (1, -1):
                ax.axhline(100 * sign * eps, color=colour, lw=0.8, ls="--", alpha=0.7)
    ax.axhline(0, color="0.5", lw=0.6)
    ax.set_xlabel("simulated time t [s]")
    ax.set_ylabel("(V - V0) / V0 [%]")
    ax.set_title(args.title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(args.out)
    print(args.out)


if __name__ == "__main__":
    main(sys.argv[1:])
