#!/usr/bin/python3
"""Runs the benchmark corpus (experiments/benchmark/corpus.json) over seeds and writes its page.

Each case is run as `softpath run CONFIG --seed S --out OUT/<case>/seed_S --quiet [--set ...]`.
Every run's result.json is read back (success, stop reason, timings, peak strain, volume
error) and its frames are checked independently of the simulator: no robot node inside an
obstacle of scene.obj deeper than the run's contact tolerance (experiments/benchmark/
frame_check.py). The page (default docs/benchmark.md) has the command, the machine, one row per
case, the totals and one picture per case (experiments/plot_run.py on the first successful seed,
else the first seed, into docs/benchmark/<case>.png); every run goes to a JSON file too.

Usage:
  run_benchmark.py [--corpus FILE] [--binary PATH] [--seeds 1-10] [--cases NAME,...] [--jobs J]
                   [--out DIR] [--timeout S] [--doc FILE.md] [--json FILE] [--set KEY=VALUE ...]
                   [--no-pictures]

Progress goes to stderr, one line per run. Exit code: 0 every run executed (goal or honest
failure), 1 a run exited with 2, crashed or timed out (the page is still written), 2 bad input.
"""
import argparse
import concurrent.futures
import json
import os
import shutil
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(HERE, "benchmark"))
import frame_check  # noqa: E402
import report  # noqa: E402

DEFAULT_CORPUS = os.path.join(HERE, "benchmark", "corpus.json")


def parse_seeds(text):
    seeds = []
    for part in text.split(","):
        a, _, b = part.partition("-")
        if not a.strip().isdigit() or (b and not b.strip().isdigit()):
            raise ValueError(f"bad seeds {text!r}: use N, A-B or A,B,...")
        seeds += list(range(int(a), int(b) + 1)) if b else [int(a)]
    return seeds


def find_binary(given):
    for candidate in ([given] if given else [os.path.join(ROOT, "build", "experiments", "softpath"), shutil.which("softpath")]):
        if candidate and os.path.isfile(candidate) and os.access(candidate, os.X_OK):
            return os.path.abspath(candidate)
    return None


def load_cases(corpus_path, names):
    with open(corpus_path) as f:
        corpus = json.load(f)
    folder = os.path.dirname(os.path.abspath(corpus_path))
    cases = corpus["cases"]
    for c in cases:
        c["config_path"] = os.path.normpath(os.path.join(folder, c["config"]))
    if names:
        known = {c["name"] for c in cases}
        unknown = [n for n in names if n not in known]
        if unknown:
            raise ValueError(f"unknown case(s) {', '.join(unknown)}; the corpus has {', '.join(sorted(known))}")
        cases = [c for c in cases if c["name"] in names]
    return cases


def run_one(binary, case, seed, out_root, timeout, sets):
    out = os.path.join(out_root, case["name"], f"seed_{seed}")
    if os.path.isdir(out):
        shutil.rmtree(out)  # never read a previous run's files
    os.makedirs(out)
    cmd = [binary, "run", case["config_path"], "--seed", str(seed), "--out", out, "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    run = {"case": case["name"], "seed": seed, "out": out, "exit_code": None, "error": None}
    t0 = time.monotonic()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        run["exit_code"] = p.returncode
        if p.returncode not in (0, 1):
            lines = (p.stderr.strip() or p.stdout.strip() or "no message").splitlines()
            run["error"] = f"exit code {p.returncode}: {lines[-1]}"
    except subprocess.TimeoutExpired:
        run["error"] = f"timed out after {timeout:g} s"
    run["wall_s"] = time.monotonic() - t0
    if run["error"] is None:
        read_result(run, out)
    return run


def read_result(run, out):
    try:
        with open(os.path.join(out, "result.json")) as f:
            r = json.load(f)
    except (OSError, ValueError) as e:
        run["error"] = f"cannot read result.json: {e}"
        return
    physics, timing = r.get("physics", {}), r.get("timing", {})
    run.update(name=r.get("name"), success=bool(r.get("success")), stopped=r.get("stopped"), stop_reason=r.get("stop_reason", ""),
               total_s=timing.get("total_s"), steps=timing.get("steps"), max_strain=physics.get("max_strain"),
               max_volume_error=physics.get("max_volume_error"), max_penetration=physics.get("max_penetration"),
               replans=r.get("path", {}).get("replans"), prune_reasons=r.get("path", {}).get("prune_reasons", []),
               roadmap_connected=r.get("roadmap", {}).get("connected"),
               contact_tolerance=r.get("resolved", {}).get("contact_tolerance"))
    try:
        run["frame_check"] = frame_check.check_run(out, run["contact_tolerance"])
    except (OSError, ValueError) as e:
        run["frame_check"] = {"error": str(e), "clean": False}


def progress(run, index, total):
    if run["error"]:
        what = run["error"]
    else:
        fc = run["frame_check"]
        frames = "frames clean" if fc.get("clean") else f"frames DIRTY (max depth {fc.get('max_depth', float('nan')):.4g})"
        what = f"{'goal' if run['success'] else run['stopped']}, {run['total_s']:.2f} s, {frames}"
    print(f"[{index}/{total}] {run['case']} seed {run['seed']}: {what} (wall {run['wall_s']:.1f} s)",
          file=sys.stderr, flush=True)


def run_all(binary, cases, seeds, out_root, timeout, sets, jobs):
    tasks = [(c, s) for c in cases for s in seeds]
    runs = [None] * len(tasks)
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = {pool.submit(run_one, binary, c, s, out_root, timeout, sets): i for i, (c, s) in enumerate(tasks)}
        for done, future in enumerate(concurrent.futures.as_completed(futures), 1):
            runs[futures[future]] = future.result()
            progress(runs[futures[future]], done, len(tasks))
    return runs


def save_small(source, target):
    """Copies the PNG, as a 256-colour palette image when Pillow is there (a third of the size)."""
    try:
        from PIL import Image
    except ImportError:
        shutil.copyfile(source, target)
        return
    with Image.open(source) as im:
        im.convert("RGB").quantize(colors=256, method=Image.Quantize.MEDIANCUT).save(target, optimize=True)


def pictures(cases, runs, folder):
    """One snapshot per case from plot_run.py (800 x 600), into folder/<case>.png."""
    os.makedirs(folder, exist_ok=True)
    shown = {}
    for case in cases:
        mine = [r for r in runs if r["case"] == case["name"] and not r["error"]]
        if not mine:
            continue
        run = next((r for r in mine if r["success"]), mine[0])
        tmp = os.path.join(run["out"], "plots")
        cmd = [sys.executable, os.path.join(HERE, "plot_run.py"), run["out"], "--frames", "0,50%,100%",
               "--color-by", "strain", "--dpi", "100", "--out", tmp]
        p = subprocess.run(cmd, capture_output=True, text=True)
        made = os.path.join(tmp, f"{run['name']}.png")
        if p.returncode != 0 or not os.path.isfile(made):
            print(f"picture of {case['name']} failed: {p.stderr.strip()}", file=sys.stderr)
            continue
        target = os.path.join(folder, f"{case['name']}.png")
        save_small(made, target)
        shown[case["name"]] = {"seed": run["seed"], "success": run["success"], "path": target}
    return shown


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--corpus", default=DEFAULT_CORPUS, help="corpus.json (default experiments/benchmark/corpus.json)")
    ap.add_argument("--binary", help="softpath executable (default build/experiments/softpath, else softpath on the PATH)")
    ap.add_argument("--seeds", default="1-10", help="N, A-B or A,B,... (default 1-10)")
    ap.add_argument("--cases", help="comma-separated case names (default: every case)")
    ap.add_argument("--jobs", type=int, default=1, help="runs at a time (default 1: honest timings)")
    ap.add_argument("--out", default=os.path.join("out", "benchmark"), help="run outputs (default out/benchmark)")
    ap.add_argument("--timeout", type=float, default=60.0, help="seconds per run (default 60)")
    ap.add_argument("--doc", default=os.path.join(ROOT, "docs", "benchmark.md"), help="page to write (default docs/benchmark.md)")
    ap.add_argument("--json", help="every run and the summaries (default OUT/results.json)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="passed to every run")
    ap.add_argument("--no-pictures", action="store_true", help="skip the pictures")
    args = ap.parse_args(argv)
    binary = find_binary(args.binary)
    try:
        seeds = parse_seeds(args.seeds)
        cases = load_cases(args.corpus, args.cases.split(",") if args.cases else None)
    except (OSError, ValueError, KeyError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    if binary is None:
        print(f"error: no softpath binary{' at ' + args.binary if args.binary else ''}", file=sys.stderr)
        return 2
    if args.jobs < 1 or any("=" not in s for s in args.set):
        print("error: --jobs must be >= 1 and --set takes KEY=VALUE", file=sys.stderr)
        return 2
    started = time.time()
    runs = run_all(binary, cases, seeds, os.path.abspath(args.out), args.timeout, args.set, args.jobs)
    folder = os.path.splitext(args.doc)[0]
    shown = {} if args.no_pictures else pictures(cases, runs, folder)
    summaries = [report.summarise(c, [r for r in runs if r["case"] == c["name"]]) for c in cases]
    meta = report.metadata(argv, ROOT, binary, started, seeds)
    report.write_markdown(args.doc, summaries, report.totals(summaries, runs), meta, shown)
    with open(args.json or os.path.join(args.out, "results.json"), "w") as f:
        json.dump({"meta": meta, "cases": summaries, "runs": runs}, f, indent=1, default=str)
    print(f"wrote {args.doc}", file=sys.stderr)
    return 1 if any(r["error"] for r in runs) else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
