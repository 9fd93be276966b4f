#!/usr/bin/python3
"""Runs the paper's scenarios over several seeds and writes our Table I next to the paper's.

Each config is run as `softpath run CONFIG --seed S --out OUT/<config stem>/seed_S --quiet` for
every seed; every result.json is read back and summarised per scenario (median and range over
the seeds) in a Markdown page (default docs/results.md), with the paper's Table I (Gayle, Lin,
Manocha, ICRA 2005, section VI), the ratios paper / ours, the goals checked, the machine, the git
commit and the command line. The same numbers go to FILE.json (summary and every run) and
FILE.csv (one row per run) next to the Markdown page.

Usage:
  run_scenarios.py [CONFIG ...] [--configs CONFIG ...] [--seeds N|A-B|A,B,...] [--binary PATH]
                   [--out DIR] [--jobs J] [--results-md FILE.md] [--timeout SECONDS]

Without configs it runs experiments/{ball_in_cup,many_spheres,walls_with_holes,tunnel}.yaml and
skips, with a note, those that do not exist yet. A config given by name must exist. --seeds N
means seeds 1..N (default 10). Timings are the most honest with --jobs 1 (the default).

Exit code: 0 every run executed (goal reached or honest failure), 1 a run exited with 2, crashed
or timed out (the page is still written), 2 bad input (nothing runs).
"""
import argparse
import concurrent.futures
import csv
import datetime
import json
import math
import os
import platform
import shlex
import shutil
import statistics
import subprocess
import sys
import tempfile
import textwrap
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_CONFIGS = ["ball_in_cup", "many_spheres", "walls_with_holes", "tunnel"]

# Table I of the paper (section VI), on a 1.5 GHz Pentium-M laptop (the caption says Pentium-4).
# The paper has no total column: total = path estimation + simulation.
PAPER = {
    "ball_in_cup": {"title": "Ball in Cup", "paper_row": "Ball In Cup", "obstacle_triangles": 500,
                    "robot_triangles": 320, "path_estimation_s": 1.0, "simulation_s": 41.5,
                    "mean_step_s": 0.015},
    "many_spheres": {"title": "Many Spheres", "paper_row": "Sphere World", "obstacle_triangles": 3200,
                     "robot_triangles": 320, "path_estimation_s": 1.0, "simulation_s": 333.16,
                     "mean_step_s": 0.077},
    "walls_with_holes": {"title": "Walls with Holes", "paper_row": "Holes In Walls", "obstacle_triangles": 216,
                         "robot_triangles": 720, "path_estimation_s": 48.0, "simulation_s": 605.958,
                         "mean_step_s": 0.037},
    "tunnel": {"title": "Tunnel", "paper_row": "Tunnel", "obstacle_triangles": 72, "robot_triangles": 720,
               "path_estimation_s": 575.0, "simulation_s": 833.24, "mean_step_s": 0.068},
}
for _row in PAPER.values():
    _row["total_s"] = _row["path_estimation_s"] + _row["simulation_s"]

# Other names a scenario's config or result.json `name` may carry (the paper's own names).
ALIASES = {"sphere_world": "many_spheres", "spheres": "many_spheres", "holes_in_walls": "walls_with_holes",
           "walls": "walls_with_holes"}


def paper_key(stem, name):
    """The PAPER row of a scenario, from its config's file name or its result.json name."""
    for key in (stem, name):
        key = ALIASES.get(key, key)
        if key in PAPER:
            return key
    return None


# The goals the table is checked against.
GOAL_TOTAL_S = 10.0          # every run, end to end
GOAL_STEP_FACTOR = 30.0      # median mean step at least this many times below the paper's
GOAL_SUCCESS_FRACTION = 0.9  # at least 9 of 10 seeds reach the goal


class InputError(Exception):
    pass


def parse_seeds(text):
    """'N' -> 1..N, 'A-B' -> A..B, 'A,B,C' -> those seeds."""
    try:
        if "," in text:
            seeds = [int(s) for s in text.split(",") if s.strip()]
        elif "-" in text.strip("-"):
            a, b = text.split("-", 1)
            seeds = list(range(int(a), int(b) + 1))
        else:
            seeds = list(range(1, int(text) + 1))
    except ValueError:
        raise InputError(f"--seeds {text!r}: expected N (seeds 1..N), A-B or A,B,...")
    if not seeds or any(s < 0 for s in seeds):
        raise InputError(f"--seeds {text!r}: no seeds, or a negative seed")
    return seeds


def find_binary(given):
    if given:
        if not (os.path.isfile(given) and os.access(given, os.X_OK)):
            raise InputError(f"--binary {given}: no such executable")
        return os.path.abspath(given)
    for candidate in (os.path.join(ROOT, "build", "experiments", "softpath"), shutil.which("softpath")):
        if candidate and os.path.isfile(candidate) and os.access(candidate, os.X_OK):
            return os.path.abspath(candidate)
    raise InputError("no softpath executable: build it (cmake --build build) or pass --binary PATH")


def resolve_configs(positional, option):
    given = list(positional or []) + list(option or [])
    if given:
        missing = [c for c in given if not os.path.isfile(c)]
        if missing:
            raise InputError("no such config: " + ", ".join(missing))
        return [os.path.abspath(c) for c in given], []
    configs, skipped = [], []
    for name in DEFAULT_CONFIGS:
        path = os.path.join(ROOT, "experiments", name + ".yaml")
        (configs if os.path.isfile(path) else skipped).append(path)
    if not configs:
        raise InputError("none of the default scenario configs exists under experiments/")
    return configs, skipped


def run_measured(cmd, timeout):
    """Runs cmd; returns (exit code or None on timeout, stdout, stderr, CPU seconds user + system).
    The CPU time is the process's own (os.wait4), so it counts little of the time a busy machine
    makes it wait, unlike the wall times in result.json."""
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        p = subprocess.Popen(cmd, stdout=out, stderr=err, text=True)
        deadline = time.monotonic() + timeout
        while True:
            pid, status, usage = os.wait4(p.pid, os.WNOHANG)
            if pid == p.pid:
                break
            if time.monotonic() > deadline:
                p.kill()
                p.wait()
                return None, "", "", math.nan
            time.sleep(0.005)
        p.returncode = os.waitstatus_to_exitcode(status)  # reaped here: keep Popen from waiting again
        out.seek(0)
        err.seek(0)
        code = p.returncode if p.returncode >= 0 else 128 - p.returncode
        return code, out.read(), err.read(), usage.ru_utime + usage.ru_stime


def run_one(binary, config, seed, out_dir, timeout):
    os.makedirs(out_dir, exist_ok=True)
    result_path = os.path.join(out_dir, "result.json")
    if os.path.exists(result_path):
        os.remove(result_path)  # never read a previous run's result
    cmd = [binary, "run", config, "--seed", str(seed), "--out", out_dir, "--quiet"]
    run = {"config": config, "seed": seed, "out": out_dir, "exit_code": None, "error": None, "result": None}
    code, stdout, stderr, cpu_s = run_measured(cmd, timeout)
    run["cpu_s"] = cpu_s
    if code is None:
        run["error"] = f"timed out after {timeout:g} s"
    else:
        run["exit_code"] = code
        run["summary"] = stdout.strip()
        if code not in (0, 1):
            message = (stderr.strip() or stdout.strip() or "no message").splitlines()[-1]
            run["error"] = f"exit code {code}: " + (message[len("error: "):] if message.startswith("error: ") else message)
    if run["error"] is None:
        try:
            with open(result_path) as f:
                run["result"] = json.load(f)
        except (OSError, ValueError) as e:
            run["error"] = f"cannot read {result_path}: {e}"
    return run


def get(d, *keys, default=math.nan):
    for k in keys:
        if not isinstance(d, dict) or k not in d:
            return default
        d = d[k]
    return d


def contact_tolerance(result):
    tol = get(result, "resolved", "contact_tolerance")
    if isinstance(tol, (int, float)) and not math.isnan(tol):
        return float(tol)
    tol = get(result, "config", "contact", "tolerance")
    return float(tol) if isinstance(tol, (int, float)) else math.nan


def shown_path(path):
    """A path relative to the repository when inside it, else absolute."""
    rel = os.path.relpath(path, ROOT)
    return path if rel.startswith("..") else rel


def shown_binary(path):
    """The executable as the page names it: relative to the repository when inside it; else
    relative to its CMake build tree, written BUILD/..., so that no page names a folder of the
    machine that made it."""
    rel = os.path.relpath(os.path.abspath(path), ROOT)
    if not rel.startswith(".."):
        return rel
    d = os.path.dirname(os.path.abspath(path))
    for _ in range(3):
        if os.path.isfile(os.path.join(d, "CMakeCache.txt")):
            return os.path.join("BUILD", os.path.relpath(os.path.abspath(path), d))
        d = os.path.dirname(d)
    return os.path.basename(path)


def shown_out(path):
    """A run's output folder: relative to the repository when inside it, else OUT/<scenario>/seed_S."""
    rel = os.path.relpath(path, ROOT)
    if not rel.startswith(".."):
        return rel
    parts = os.path.normpath(path).split(os.sep)
    return os.path.join("OUT", *parts[-2:])


def shown_command(argv, binary):
    """The command line with every path outside the repository named as on the page: the
    executable by shown_binary, --out as OUT, any other file by its name."""
    def shown(option, value):
        if os.path.relpath(os.path.abspath(value), ROOT).startswith(".."):
            return shown_binary(value) if option == "--binary" else ("OUT" if option == "--out" else os.path.basename(value))
        return os.path.relpath(os.path.abspath(value), ROOT) if os.path.isabs(value) else value
    out, i = [], 0
    while i < len(argv):
        a = argv[i]
        if a.startswith("--") and "=" in a:
            option, value = a.split("=", 1)
            out.append(option + "=" + (shown(option, value) if os.sep in value else value))
        elif a.startswith("--") or os.sep not in a:
            out.append(a)
        else:
            out.append(shown(argv[i - 1] if i else "", a))
        i += 1
    return out


def run_row(run, scenario):
    """One flat row per run (the CSV and the per-run list of the JSON)."""
    r = run["result"] or {}
    t = r.get("timing", {})
    roadmap_s, query_s = get(t, "roadmap_s"), get(t, "path_estimation_s")
    return {
        "scenario": scenario, "name": r.get("name", scenario), "seed": run["seed"],
        "exit_code": run["exit_code"], "error": run["error"] or "",
        "success": r.get("success", False) is True, "stopped": r.get("stopped", ""),
        "obstacle_triangles": r.get("obstacle_triangles", math.nan),
        "robot_triangles": r.get("robot_triangles", math.nan),
        "roadmap_s": roadmap_s, "path_query_s": query_s,
        "path_estimation_s": roadmap_s + query_s,
        "simulation_s": get(t, "simulation_s"), "mean_step_s": get(t, "mean_step_s"),
        "total_s": get(t, "total_s"), "cpu_s": run.get("cpu_s", math.nan), "steps": get(t, "steps"),
        "replans": get(r, "path", "replans"), "pruned_links": get(r, "path", "pruned_links"),
        "max_volume_error": get(r, "physics", "max_volume_error"),
        "max_strain": get(r, "physics", "max_strain"),
        "max_penetration": get(r, "physics", "max_penetration"),
        "contact_tolerance": contact_tolerance(r),
        "final_goal_distance": get(r, "physics", "final_goal_distance"),
        "out": shown_out(run["out"]),
    }


STAT_KEYS = ["path_estimation_s", "simulation_s", "mean_step_s", "total_s", "cpu_s", "steps", "replans",
             "max_volume_error", "max_strain", "max_penetration", "contact_tolerance"]


def errors_by_message(rows):
    """'seeds 1, 2: message' for the runs that did not execute, one entry per distinct message."""
    seeds = {}
    for r in rows:
        if r["error"]:
            seeds.setdefault(r["error"], []).append(str(r["seed"]))
    return [f"seed{'s' if len(v) > 1 else ''} {', '.join(v)}: {m}" for m, v in seeds.items()]


def summarise(scenario, rows):
    done = [r for r in rows if not r["error"]]
    s = {"scenario": scenario, "name": done[0]["name"] if done else scenario, "runs": len(rows),
         "executed": len(done), "successes": sum(r["success"] for r in done),
         "errors": errors_by_message(rows)}
    for key in ("obstacle_triangles", "robot_triangles"):
        values = sorted({r[key] for r in done})
        s[key] = values[0] if len(values) == 1 else values
    for key in STAT_KEYS:
        values = [float(r[key]) for r in done if not math.isnan(float(r[key]))]
        s[key] = ({"median": statistics.median(values), "min": min(values), "max": max(values)}
                  if values else None)
    ok = [r for r in done if r["success"]]
    s["penetration_within_tolerance"] = all(r["max_penetration"] <= r["contact_tolerance"] for r in ok)
    s["paper_row"] = paper_key(scenario, s["name"])
    paper = PAPER.get(s["paper_row"])
    if paper:
        s["paper"] = dict(paper)
        s["ratio_paper_over_ours"] = {
            k: paper[k] / s[k]["median"] for k in ("path_estimation_s", "simulation_s", "mean_step_s", "total_s")
            if s[k] and s[k]["median"] > 0}
        s["ratio_paper_over_fastest_seed"] = {
            k: paper[k] / s[k]["min"] for k in ("path_estimation_s", "simulation_s", "mean_step_s", "total_s")
            if s[k] and s[k]["min"] > 0}
    s["goals"] = goals(s, paper)
    return s


def goals(s, paper):
    g = {}
    if s["total_s"]:
        g["total_under_10s"] = s["errors"] == [] and s["total_s"]["max"] < GOAL_TOTAL_S
    if paper and s["mean_step_s"]:
        g["step_30x_below_paper"] = paper["mean_step_s"] / s["mean_step_s"]["median"] >= GOAL_STEP_FACTOR
    g["success_9_of_10"] = s["successes"] >= GOAL_SUCCESS_FRACTION * s["runs"]
    if s["successes"] > 0:
        g["penetration_within_tolerance"] = s["penetration_within_tolerance"]
    return g


def sig(x, digits=3):
    """A number with `digits` significant digits, plain notation where reasonable."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "–"
    if x == 0:
        return "0"
    if abs(x) >= 10 ** digits:
        return f"{x:.0f}"
    if abs(x) < 1e-3:
        return f"{x:.{digits - 1}e}"
    return f"{x:.{digits}g}" if abs(x) >= 1 else f"{x:.{digits - 1 - math.floor(math.log10(abs(x)))}f}"


def stat(s, key, scale=1.0, integer=False):
    v = s.get(key)
    if not v:
        return "–"
    f = (lambda x: str(int(round(x * scale)))) if integer else (lambda x: sig(x * scale))
    med, lo, hi = f(v["median"]), f(v["min"]), f(v["max"])
    return med if lo == hi else f"{med} ({lo}–{hi})"


def triangles(value):
    if isinstance(value, list):
        return "/".join(str(v) for v in value) if value else "–"
    return str(value)


def yes_no(flag):
    return "yes" if flag else "**no**"


def machine():
    info = {"cpu": platform.processor() or platform.machine(), "logical_cpus": os.cpu_count()}
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                key, _, value = line.partition(":")
                key, value = key.strip(), value.strip()
                if key == "model name" and "model_name" not in info:
                    info["cpu"] = info["model_name"] = value
                elif key == "cpu MHz" and "mhz" not in info:
                    info["mhz"] = float(value)
                elif key == "flags" and "simd" not in info:
                    flags = value.split()
                    info["simd"] = [f for f in ("sse4_2", "avx", "avx2", "avx512f") if f in flags]
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemTotal:"):
                    info["memory_gib"] = round(int(line.split()[1]) / 2**20, 1)
    except (OSError, ValueError):
        pass
    os_name = platform.system()
    try:
        with open("/etc/os-release") as f:
            for line in f:
                if line.startswith("PRETTY_NAME="):
                    os_name = line.split("=", 1)[1].strip().strip('"')
    except OSError:
        pass
    info["os"] = f"{os_name}, kernel {platform.release()}"
    return info


def build_info(binary):
    """Compiler and build type from the CMake cache of the build tree the binary belongs to, and
    the compiler string GCC or Clang leave in the executable's .comment section."""
    info = {"binary": binary}
    d = os.path.dirname(binary)
    for _ in range(3):
        cache = os.path.join(d, "CMakeCache.txt")
        if os.path.isfile(cache):
            with open(cache, errors="replace") as f:
                for line in f:
                    for key in ("CMAKE_BUILD_TYPE", "CMAKE_CXX_COMPILER", "CMAKE_CXX_FLAGS_RELEASE"):
                        if line.startswith(key + ":"):
                            info[key] = line.split("=", 1)[1].strip()
            break
        d = os.path.dirname(d)
    try:
        with open(binary, "rb") as f:
            data = f.read()
        for marker in (b"GCC: (", b"clang version"):
            i = data.find(marker)
            if i >= 0:
                info["compiler"] = data[i:data.index(b"\0", i)].decode(errors="replace")
                break
    except OSError:
        pass
    return info


def git_commit():
    try:
        head = subprocess.run(["git", "-C", ROOT, "rev-parse", "HEAD"], capture_output=True, text=True,
                              check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, check=True).stdout.strip()
        return head + (" (with uncommitted changes)" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown (not a git checkout)"


def loadavg():
    try:
        with open("/proc/loadavg") as f:
            return " ".join(f.read().split()[:3])
    except OSError:
        return "unknown"


def paragraph(text):
    return textwrap.fill(text, width=100, break_long_words=False, break_on_hyphens=False)


def title(s):
    return PAPER[s["paper_row"]]["title"] if s["paper_row"] else s["name"]


def write_markdown(path, summaries, meta):
    L = []
    L.append("# Results: the four scenarios against the paper's Table I")
    L.append("")
    L.append(paragraph(f"Generated by `experiments/run_scenarios.py`; rerun it to update this page (and "
             f"`{os.path.basename(meta['json'])}`, `{os.path.basename(meta['csv'])}` beside it). "
             f"Every number below is over seeds {meta['seeds_text']} of each scenario: the median, "
             "then the range over the seeds in brackets."))
    L.append("")
    if meta["skipped"]:
        L.append(paragraph("Not run, config not written yet: " + ", ".join(f"`{os.path.relpath(p, ROOT)}`" for p in meta["skipped"]) + "."))
        L.append("")
    L.append("## Ours")
    L.append("")
    L.append("| scenario | obstacle tris | robot tris | path estimation (s) | simulation (s) | mean step (ms) | "
             "total (s) | CPU (s) | steps | replans | max volume error | max penetration | contact tolerance | success |")
    L.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for s in summaries:
        L.append(f"| {title(s)} | {triangles(s['obstacle_triangles'])} | {triangles(s['robot_triangles'])} | "
                 f"{stat(s, 'path_estimation_s')} | {stat(s, 'simulation_s')} | {stat(s, 'mean_step_s', 1e3)} | "
                 f"{stat(s, 'total_s')} | {stat(s, 'cpu_s')} | {stat(s, 'steps', integer=True)} | {stat(s, 'replans', integer=True)} | "
                 f"{stat(s, 'max_volume_error')} | {stat(s, 'max_penetration')} | {stat(s, 'contact_tolerance')} | "
                 f"{s['successes']}/{s['runs']}" + (f", {s['runs'] - s['executed']} did not run" if s["executed"] < s["runs"] else "") + " |")
    L.append("")
    L.append(paragraph("Path estimation is the roadmap's construction (`timing.roadmap_s`) plus the path queries "
             "(`timing.path_estimation_s`: Dijkstra and shortcuts, at the start and at every replan); "
             "simulation is `timing.simulation_s`, the wall time of the stepping loop; mean step is "
             "simulation / steps; total is `timing.total_s`, the whole `softpath run` from loading the "
             "scene to writing result.json (frames included); CPU is the user and system time of the "
                       "whole `softpath` process, its start (loading the libraries, restarting itself with "
                       "one BLAS thread) included, which total is not; softpath runs on one thread, and a "
                       "busy machine inflates CPU time much less than wall time. The max penetration is the deepest any "
             "node ended a step inside an obstacle; the contact tolerance is `resolved.contact_tolerance`."))
    errors = [(title(s), e) for s in summaries for e in s["errors"]]
    if errors:
        L.append("")
        L.append(paragraph("Runs that did not execute: " + "; ".join(f"{n} {e}" for n, e in errors) + "."))
    L.append("")
    L.append("## The paper's Table I")
    L.append("")
    L.append(paragraph("Gayle, Lin, Manocha, ICRA 2005, section VI, on a laptop with a 1.5 GHz Pentium-M (the "
             "table's caption says Pentium-4), 512 MB of memory. The paper gives no total: it is path "
             "estimation + simulation here."))
    L.append("")
    L.append("| scenario | paper's name | obstacle tris | robot tris | path estimation (s) | simulation (s) | "
             "mean step (ms) | total (s) |")
    L.append("|---|---|---|---|---|---|---|---|")
    for key in DEFAULT_CONFIGS:
        p = PAPER[key]
        L.append(f"| {p['title']} | {p['paper_row']} | {p['obstacle_triangles']} | {p['robot_triangles']} | "
                 f"{p['path_estimation_s']:g} | {p['simulation_s']:g} | {p['mean_step_s'] * 1e3:g} | "
                 f"{p['total_s']:g} |")
    L.append("")
    L.append("## Paper / ours")
    L.append("")
    L.append(paragraph("How many times less time softpath takes: the paper's number over our median, "
                       "then over our fastest seed in brackets (on a shared machine the fastest seed is "
                       "the one least slowed by other processes)."))
    L.append("")
    L.append("| scenario | path estimation | simulation | mean step | total |")
    L.append("|---|---|---|---|---|")
    for s in summaries:
        ratio = s.get("ratio_paper_over_ours")
        if ratio is None:
            L.append(f"| {title(s)} | – | – | – | – |")
            continue
        fastest = s.get("ratio_paper_over_fastest_seed", {})
        cells = [(f"{ratio[k]:.0f}×" + (f" ({fastest[k]:.0f}×)" if k in fastest and s["executed"] > 1 else ""))
                 if k in ratio else "–" for k in ("path_estimation_s", "simulation_s", "mean_step_s", "total_s")]
        L.append(f"| {title(s)} | " + " | ".join(cells) + " |")
    L.append("")
    L.append("## Goals")
    L.append("")
    L.append(f"- end to end under {GOAL_TOTAL_S:g} s: the slowest seed's `timing.total_s`;")
    L.append(f"- mean step at least {GOAL_STEP_FACTOR:g}× below the paper's: the median over the seeds;")
    L.append(f"- at least {GOAL_SUCCESS_FRACTION * 10:g} of 10 seeds reach the goal;")
    L.append("- max penetration within the contact tolerance in every successful run.")
    L.append("")
    L.append("| scenario | total < 10 s | step ≥ 30× below paper | ≥ 9/10 succeed | penetration ≤ tolerance |")
    L.append("|---|---|---|---|---|")
    for s in summaries:
        g = s["goals"]
        cells = [yes_no(g[k]) if k in g else "–" for k in
                 ("total_under_10s", "step_30x_below_paper", "success_9_of_10", "penetration_within_tolerance")]
        L.append(f"| {title(s)} | " + " | ".join(cells) + " |")
    L.append("")
    L.append("## How these numbers were made")
    L.append("")
    m, b = meta["machine"], meta["build"]
    cpu = m["cpu"] + (f" at {m['mhz']:.0f} MHz" if "mhz" in m else "")
    cpu += f" ({', '.join(m['simd'])})" if m.get("simd") else ""
    memory = f", {m['memory_gib']:g} GiB of memory" if "memory_gib" in m else ""
    L.append(f"- machine: {cpu}, {m['logical_cpus']} logical CPUs{memory}; {m['os']}")
    compiler = b.get("compiler", b.get("CMAKE_CXX_COMPILER", "unknown"))
    build_type = b.get("CMAKE_BUILD_TYPE", "unknown")
    flags = b.get("CMAKE_CXX_FLAGS_RELEASE", "")
    L.append(f"- compiler: {compiler}; build type {build_type}" + (f" ({flags})" if build_type == "Release" and flags else ""))
    at_a_time = "one run at a time" if meta["jobs"] == 1 else f"{meta['jobs']} runs at a time"
    shown = shown_binary(b["binary"])
    L.append(f"- executable: `{shown}`" + (" (a build tree outside the repository)" if shown.startswith("BUILD/") else ""))
    L.append(f"- date: {meta['date']}; {at_a_time}; load average (1, 5, 15 min) {meta['load_before']} "
             f"before, {meta['load_after']} after")
    L.append(f"- git commit: {meta['commit']}")
    L.append(f"- command (from the repository's root): `{meta['command']}`")
    L.append("- each run: `softpath run CONFIG --seed S --out OUT/<scenario>/seed_S --quiet`")
    L.append("")
    busy = [float(x) for x in meta["load_before"].split()[:1] + meta["load_after"].split()[:1]
            if x.replace(".", "", 1).isdigit()]
    if busy and max(busy) > (m["logical_cpus"] or 1):
        L.append(paragraph(f"The machine was shared: a load average above its {m['logical_cpus']} CPUs "
                           "means other processes competed for them, and the timings above are longer "
                           "than on an idle machine."))
        L.append("")
    # Figures of the scenarios, where docs/figures holds them (experiments/plot_run.py).
    figures_dir = os.path.join(os.path.dirname(os.path.abspath(path)), "figures")
    shown = [s for s in summaries if os.path.exists(os.path.join(figures_dir, s["scenario"] + ".png"))]
    if shown:
        L.append("## Figures")
        L.append("")
        for s in shown:
            stem = s["scenario"]
            L.append(f"![{title(s)}: the robot along its path, coloured by strain](figures/{stem}.png)")
            L.append("")
            if os.path.exists(os.path.join(figures_dir, stem + "_timeseries.png")):
                L.append(f"{title(s)} over time: [figures/{stem}_timeseries.png](figures/{stem}_timeseries.png)")
                L.append("")
    with open(path, "w") as f:
        f.write("\n".join(L))


def finite(value):
    """NaN and infinity as null: JSON has neither."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: finite(v) for k, v in value.items()}
    if isinstance(value, list):
        return [finite(v) for v in value]
    return value


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        for row in rows:  # booleans as in result.json; NaN as an empty cell
            w.writerow({k: ("true" if v else "false") if isinstance(v, bool) else
                        "" if isinstance(v, float) and math.isnan(v) else v for k, v in row.items()})


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="\n\n".join(__doc__.split("\n\n")[1:]))
    ap.add_argument("config", nargs="*", help="scenario configs (default: the four of the paper)")
    ap.add_argument("--configs", nargs="+", metavar="CONFIG", help="scenario configs, as well as or instead of positional ones")
    ap.add_argument("--seeds", default="10", help="N (seeds 1..N), A-B or A,B,... (default 10)")
    ap.add_argument("--binary", help="the softpath executable (default build/experiments/softpath, else PATH)")
    ap.add_argument("--out", default=os.path.join("out", "scenarios"), help="run outputs go to OUT/<scenario>/seed_S (default out/scenarios)")
    ap.add_argument("--jobs", type=int, default=1, help="runs at a time (default 1: the most honest timings)")
    ap.add_argument("--results-md", default=os.path.join(ROOT, "docs", "results.md"),
                    help="the Markdown page (default docs/results.md); .json and .csv go beside it")
    ap.add_argument("--timeout", type=float, default=900.0, help="seconds before a run is stopped (default 900)")
    args = ap.parse_args(argv)
    try:
        if args.jobs < 1:
            raise InputError("--jobs must be at least 1")
        if args.timeout <= 0:
            raise InputError("--timeout must be positive")
        seeds = parse_seeds(args.seeds)
        binary = find_binary(args.binary)
        configs, skipped = resolve_configs(args.config, args.configs)
        md_dir = os.path.dirname(os.path.abspath(args.results_md))
        if not os.path.isdir(md_dir):
            raise InputError(f"--results-md {args.results_md}: no such folder {md_dir}")
    except InputError as e:
        print(f"run_scenarios.py: {e}", file=sys.stderr)
        return 2
    for p in skipped:
        print(f"note: skipping {os.path.relpath(p, ROOT)}: the config does not exist yet", file=sys.stderr)

    stems = [os.path.splitext(os.path.basename(c))[0] for c in configs]
    if len(set(stems)) != len(stems):
        print("run_scenarios.py: two configs share a file name; their outputs would collide", file=sys.stderr)
        return 2
    jobs = [(stem, config, seed, os.path.join(os.path.abspath(args.out), stem, f"seed_{seed}"))
            for stem, config in zip(stems, configs) for seed in seeds]
    load_before = loadavg()
    date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    runs = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = {pool.submit(run_one, binary, config, seed, out, args.timeout): (stem, seed)
                   for stem, config, seed, out in jobs}
        for n, fut in enumerate(concurrent.futures.as_completed(futures), 1):
            stem, seed = futures[fut]
            run = fut.result()
            runs[(stem, seed)] = run
            if run["error"]:
                status = f"error: {run['error']}"
            else:
                r = run["result"]
                status = (f"{r['stopped']}, total {r['timing']['total_s']:.3g} s, "
                          f"mean step {r['timing']['mean_step_s'] * 1e3:.3g} ms")
            print(f"[{n}/{len(jobs)}] {stem} seed {seed}: {status}", flush=True)
    load_after = loadavg()

    rows, summaries = [], []
    for stem in stems:
        srows = [run_row(runs[(stem, seed)], stem) for seed in seeds]
        rows += srows
        summaries.append(summarise(stem, srows))

    base = os.path.splitext(os.path.abspath(args.results_md))[0]
    script = os.path.relpath(os.path.abspath(sys.argv[0]), ROOT)
    command = shlex.join(["python3", script] + shown_command(argv, binary))
    meta = {"date": date, "load_before": load_before, "load_after": load_after, "jobs": args.jobs,
            "seeds": seeds, "seeds_text": f"{seeds[0]}–{seeds[-1]}" if seeds == list(range(seeds[0], seeds[-1] + 1)) and len(seeds) > 1 else ", ".join(map(str, seeds)),
            "machine": machine(), "build": build_info(binary), "commit": git_commit(), "command": command,
            "skipped": skipped, "json": base + ".json", "csv": base + ".csv"}
    write_markdown(args.results_md, summaries, meta)
    with open(meta["json"], "w") as f:
        meta_out = {k: v for k, v in meta.items() if k not in ("json", "csv")}
        meta_out["skipped"] = [os.path.relpath(p, ROOT) for p in skipped]
        meta_out["build"] = dict(meta_out["build"], binary=shown_binary(binary))
        json.dump(finite({"meta": meta_out,
                          "goals": {"total_s_below": GOAL_TOTAL_S, "step_factor_below_paper": GOAL_STEP_FACTOR,
                                    "success_fraction": GOAL_SUCCESS_FRACTION},
                          "scenarios": summaries, "runs": rows}), f, indent=1, allow_nan=False)
        f.write("\n")
    write_csv(meta["csv"], rows)
    print(f"wrote {args.results_md}, {meta['json']}, {meta['csv']}")
    return 1 if any(r["error"] for r in rows) else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
