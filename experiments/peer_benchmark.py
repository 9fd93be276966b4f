#!/usr/bin/python3
"""softpath's Ball in Cup against Bullet's soft bodies, in one run, as wall time per simulated second.

  peer_benchmark.py [--binary build/experiments/softpath] [--peer build/tests/softpath_bullet_peer]
                    [--config experiments/ball_in_cup.yaml] [--runs 5] [--dts 0.016,0.008,0.004,0.002,0.001]
                    [--out /tmp/peer] [--json FILE]

softpath runs the config (`softpath run CONFIG --out DIR --quiet`); its cost is result.json's
timing.simulation_s over physics.simulated_time (the stepping loop), and total_s over the same for
the whole run. The Bullet peer (tests/bench/peer/bullet_ball_in_cup.cpp) then takes the same ball,
cup and centroid track from that run's output and steps btSoftBody at each --dts step, timing
Bullet's stepping alone and checking every step, outside the timer, that no node is inside the
cup's solid. A Bullet step counts only when the ball reaches the goal with no node ever inside;
the ratio is Bullet's largest such step against softpath. The two alternate run by run (softpath,
then Bullet at every step, then softpath again), so that the machine's load falls on both alike;
medians over --runs. docs/peer-benchmark.md.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run_softpath(binary, config, out):
    subprocess.run([binary, "run", config, "--out", out, "--quiet"], check=True)
    with open(os.path.join(out, "result.json")) as f:
        r = json.load(f)
    sim = r["physics"]["simulated_time"]
    return {
        "success": r["success"],
        "ms_per_simulated_s": 1000 * r["timing"]["simulation_s"] / sim,
        "whole_run_ms_per_simulated_s": 1000 * r["timing"]["total_s"] / sim,
        "simulated_time": sim,
        "steps": r["timing"]["steps"],
        "dt": r["config"]["simulation"]["dt"],
        "max_penetration": r["physics"]["max_penetration"],
        "contact_tolerance": r["resolved"]["contact_tolerance"],
    }


def run_peer(peer, run_dir, dt, extra):
    done = subprocess.run([peer, run_dir, "--dt", str(dt)] + extra, capture_output=True, text=True)
    if done.returncode != 0:
        return {"dt": dt, "error": done.stderr.strip(), "reached_goal": False}
    return json.loads(done.stdout)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--binary", default=os.path.join(ROOT, "build/experiments/softpath"))
    ap.add_argument("--peer", default=os.path.join(ROOT, "build/tests/softpath_bullet_peer"))
    ap.add_argument("--config", default=os.path.join(ROOT, "experiments/ball_in_cup.yaml"))
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--dts", default="0.016,0.008,0.004,0.002,0.001")
    ap.add_argument("--variants", default="gas,no-gas",
                    help="gas: softpath's gas model in the ball (kPR = nRT less the rest pressure); "
                         "no-gas: Bullet's ball as a hollow shell of springs")
    ap.add_argument("--peer-args", default="", help="more options for the peer, e.g. '--klst 0.3'")
    ap.add_argument("--out", default="/tmp/peer_benchmark")
    ap.add_argument("--json", help="write the measurements here too")
    args = ap.parse_args()
    for path, what in ((args.binary, "--binary"), (args.peer, "--peer")):
        if not os.access(path, os.X_OK):
            sys.exit(f"peer_benchmark.py: {what} {path} is not an executable (build it first; the "
                     "peer needs libbullet-dev)")
    dts = sorted((float(d) for d in args.dts.split(",")), reverse=True)
    variants = args.variants.split(",")
    extra = {v: args.peer_args.split() + (["--no-gas"] if v == "no-gas" else []) for v in variants}
    softpath = []
    bullet = {(v, dt): [] for v in variants for dt in dts}
    for k in range(args.runs):
        out = os.path.join(args.out, f"softpath_{k}")
        softpath.append(run_softpath(args.binary, args.config, out))
        for v in variants:
            for dt in dts:
                bullet[(v, dt)].append(run_peer(args.peer, out, dt, extra[v]))
        print(f"run {k + 1}/{args.runs}: softpath {softpath[-1]['ms_per_simulated_s']:.1f} ms per "
              "simulated s", file=sys.stderr)

    med = lambda rows, key: statistics.median(r[key] for r in rows)
    sp = med(softpath, "ms_per_simulated_s")
    print(f"softpath: {sp:.1f} ms per simulated s (stepping), "
          f"{med(softpath, 'whole_run_ms_per_simulated_s'):.1f} whole run; "
          f"dt {softpath[0]['dt']}, {softpath[0]['steps']} steps, success "
          f"{sum(r['success'] for r in softpath)}/{len(softpath)}, max penetration "
          f"{max(r['max_penetration'] for r in softpath):.4g} (tolerance "
          f"{softpath[0]['contact_tolerance']:.4g})")
    summary = {"softpath": softpath, "softpath_ms_per_simulated_s": sp, "bullet": {}}
    for v in variants:
        best = None
        for dt in dts:
            rows = bullet[(v, dt)]
            summary["bullet"][f"{v} {dt}"] = rows
            clean = all(r.get("reached_goal") and r.get("max_depth_inside_cup", 1) == 0
                        for r in rows)
            if all("ms_per_simulated_s" in r for r in rows):
                print(f"bullet ({v}) dt {dt:g}: {med(rows, 'ms_per_simulated_s'):.1f} ms per "
                      f"simulated s, goal {sum(bool(r['reached_goal']) for r in rows)}/{len(rows)}, "
                      f"deepest node inside the cup {max(r['max_depth_inside_cup'] for r in rows):.4g}"
                      f", steps with a node inside {max(r['steps_with_a_node_inside'] for r in rows)}"
                      + ("  <- reaches the goal, penetration-free" if clean else ""))
            else:
                print(f"bullet ({v}) dt {dt:g}: failed: {rows[0].get('error', '')}")
            if clean and best is None:
                best = dt
        if best is None:
            print(f"ratio ({v}): no step in --dts reached the goal with no node inside the cup")
            continue
        bt = med(bullet[(v, best)], "ms_per_simulated_s")
        summary[f"ratio {v}"] = {"dt": best, "bullet_ms_per_simulated_s": bt, "ratio": bt / sp}
        print(f"ratio ({v}): Bullet's penetration-free run (dt {best:g}) takes {bt / sp:.2f}x "
              "softpath's wall time per simulated second")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(summary, f, indent=1)


if __name__ == "__main__":
    main()
