#!/usr/bin/python3
"""Runs the four paper scenarios with two softpath binaries and diffs every result.json.

  compare_results.py --baseline OLD_BINARY [--candidate NEW_BINARY] [--seeds 1-3] [--out DIR]

Each scenario (experiments/{ball_in_cup,tunnel,walls_with_holes,many_spheres}.yaml) runs once per
seed with each binary (`softpath run CONFIG --seed S --out DIR --quiet`, as run_scenarios.py
does). The two result.json files are compared key by key, ignoring what depends on the clock or
the machine: keys that end in _s or _ms (wall and CPU times), time stamps, the host,
the binary and the version. Exit code 0
when every pair is identical otherwise, 1 when any differs (each difference is printed).
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENARIOS = ["ball_in_cup", "tunnel", "walls_with_holes", "many_spheres"]
# Keys whose values are timings or describe the machine and the files, not the computation.
IGNORED = re.compile(r"_s$|_ms$|^(started|finished|timestamp|date|host|hostname|binary|executable|"
                     r"commit|version)")


def parse_seeds(text):
    if "-" in text:
        a, b = text.split("-", 1)
        return list(range(int(a), int(b) + 1))
    return [int(s) for s in text.split(",")]


def strip(value, path=""):
    """The value with every ignored key dropped, recursively."""
    if isinstance(value, dict):
        return {k: strip(v, f"{path}.{k}") for k, v in value.items() if not IGNORED.search(k)}
    if isinstance(value, list):
        return [strip(v, f"{path}[{i}]") for i, v in enumerate(value)]
    return value


def differences(a, b, path=""):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                yield f"{path}.{k}: only in {'candidate' if k in b else 'baseline'}"
            else:
                yield from differences(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        for i, (x, y) in enumerate(zip(a, b)):
            yield from differences(x, y, f"{path}[{i}]")
    elif a != b:
        yield f"{path}: {json.dumps(a)[:80]} != {json.dumps(b)[:80]}"


def run(binary, config, seed, out):
    cmd = [binary, "run", config, "--seed", str(seed), "--out", out, "--quiet"]
    proc = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    path = os.path.join(out, "result.json")
    if not os.path.isfile(path):
        return proc.returncode, None
    with open(path) as f:
        return proc.returncode, strip(json.load(f))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--baseline", required=True)
    ap.add_argument("--candidate", default=os.path.join(ROOT, "build", "experiments", "softpath"))
    ap.add_argument("--seeds", default="1-3")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    out = args.out or tempfile.mkdtemp(prefix="softpath-compare-")
    failures = 0
    for name in SCENARIOS:
        config = os.path.join(ROOT, "experiments", name + ".yaml")
        for seed in parse_seeds(args.seeds):
            (ca, ra) = run(args.baseline, config, seed, os.path.join(out, "baseline", name, f"seed_{seed}"))
            (cb, rb) = run(args.candidate, config, seed, os.path.join(out, "candidate", name, f"seed_{seed}"))
            diffs = list(differences(ra, rb)) if ra is not None and rb is not None else ["no result.json"]
            if ca != cb:
                diffs.insert(0, f"exit code {ca} != {cb}")
            status = "identical" if not diffs else f"{len(diffs)} differences"
            print(f"{name:18s} seed {seed}: exit {ca}/{cb}, {status}")
            for d in diffs[:20]:
                print("    " + d)
            failures += bool(diffs)
    print(f"{failures} of {len(SCENARIOS) * len(parse_seeds(args.seeds))} runs differ (outputs in {out})")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
