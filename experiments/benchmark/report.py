"""The benchmark page: per-case summaries of the runs, totals, machine and command, pictures."""
import datetime
import os
import platform
import re
import statistics
import subprocess
from collections import Counter

PRUNE_KINDS = ("max_strain", "max_pressure_change", "stalled", "volume", "penetration")


def prune_kind(reason):
    """'274-401: max_strain' -> 'max_strain'; a link pruned because it passes where another one
    failed ('5-8: passes where 400-300 failed (stalled)') -> 'passes a failed spot (stalled)';
    other reasons with their numbers replaced by N ('stuck on the way back to milestone N')."""
    text = str(reason)
    kind = next((k for k in PRUNE_KINDS if k in text), None)
    if "passes where" in text:
        return f"passes a failed spot ({kind or 'other'})"
    return kind or re.sub(r"\d+", "N", text)[:60] or "other"


def summarise(case, runs):
    ok = [r for r in runs if not r["error"]]
    wins = [r for r in ok if r["success"]]
    times = [r["total_s"] for r in ok if r.get("total_s") is not None]
    walls = [r["wall_s"] for r in runs]
    failures = Counter(r["stopped"] if not r["error"] else "error" for r in runs if r["error"] or not r["success"])
    dirty = [r for r in ok if not r["frame_check"].get("clean")]
    prunes = Counter(prune_kind(p) for r in ok for p in r.get("prune_reasons") or [])
    np_ = case["narrowest_passage"]
    return {
        "case": case["name"], "family": case["family"], "reference": case.get("reference", False),
        "robot": case["robot"]["shape"], "width": case["robot"]["width"], "ratio": case["ratio"],
        "fits_rigidly": case["fits_rigidly"], "passage_radius": np_["radius"], "formula": np_.get("formula"),
        "runs": len(runs), "successes": len(wins), "errors": len(runs) - len(ok),
        "median_total_s": statistics.median(times) if times else None, "max_total_s": max(times) if times else None,
        "median_wall_s": statistics.median(walls) if walls else None,
        "peak_strain": max((r["max_strain"] for r in ok if r.get("max_strain") is not None), default=None),
        "max_volume_error": max((r["max_volume_error"] for r in ok if r.get("max_volume_error") is not None), default=None),
        "frames_clean": len(ok) - len(dirty), "frames_checked": len(ok),
        "max_depth": max((r["frame_check"].get("max_depth", 0.0) for r in ok), default=None),
        "dirty_successes": sum(1 for r in dirty if r["success"]),
        "failures": dict(sorted(failures.items())), "prune_reasons": dict(sorted(prunes.items())),
        "roadmap_unconnected": sum(1 for r in ok if r.get("roadmap_connected") is False),
        "replans_median": statistics.median([r["replans"] for r in ok if r.get("replans") is not None] or [0]),
        "scale": case.get("scale", 1.0), "scene_size": case.get("scene_size"), "R": case["robot"].get("R"),
        "config": os.path.normpath(os.path.join("experiments", "benchmark", case["config"])),
        "failed": [failed_run(r) for r in runs if r["error"] or not r["success"]],
    }


def failed_run(r):
    """One failed run: seed, stop reason (or error), whether the roadmap connected start and goal,
    its pruned links by kind and its timings."""
    if r["error"]:
        return {"seed": r["seed"], "stopped": "error", "detail": r["error"]}
    return {"seed": r["seed"], "stopped": r["stopped"], "roadmap_connected": r.get("roadmap_connected"),
            "prunes": dict(sorted(Counter(prune_kind(p) for p in r.get("prune_reasons") or []).items())),
            "replans": r.get("replans"), "total_s": r.get("total_s"), "steps": r.get("steps")}


def totals(summaries, runs):
    ok = [r for r in runs if not r["error"]]
    rigid = [s for s in summaries if s["fits_rigidly"]]
    squeeze = [s for s in summaries if not s["fits_rigidly"]]
    count = lambda group, key: sum(s[key] for s in group)
    return {
        "runs": len(runs), "successes": sum(1 for r in ok if r["success"]),
        "rigid_runs": count(rigid, "runs"), "rigid_successes": count(rigid, "successes"),
        "wide_runs": count([s for s in rigid if s["ratio"] <= 0.7], "runs"),
        "wide_successes": count([s for s in rigid if s["ratio"] <= 0.7], "successes"),
        "squeeze_runs": count(squeeze, "runs"), "squeeze_successes": count(squeeze, "successes"),
        "reference_runs": count([s for s in summaries if s["reference"]], "runs"),
        "reference_successes": count([s for s in summaries if s["reference"]], "successes"),
        "over_10s": sum(1 for r in runs if r["wall_s"] > 10 or (r.get("total_s") or 0) > 10),
        "dirty_successes": sum(1 for r in ok if r["success"] and not r["frame_check"].get("clean")),
        "dirty_runs": sum(1 for r in ok if not r["frame_check"].get("clean")),
        "errors": len(runs) - len(ok),
        "failures": dict(sorted(Counter(r["stopped"] if not r["error"] else "error"
                                        for r in runs if r["error"] or not r["success"]).items())),
        "prune_reasons": dict(sorted(Counter(prune_kind(p) for r in ok for p in r.get("prune_reasons") or []).items())),
        "roadmap_unconnected": sum(1 for r in ok if r.get("roadmap_connected") is False),
    }


def shown_arg(arg, root):
    """Command-line words as they may appear on the page: paths inside the repository relative to
    it, any other absolute path by its last component only."""
    if "=" in arg and not arg.startswith("/"):
        return arg
    if os.path.isabs(arg):
        real = os.path.realpath(arg)
        if real.startswith(os.path.realpath(root) + os.sep):
            return os.path.relpath(real, root)
        return "…/" + os.path.basename(arg.rstrip("/"))
    return arg


def metadata(argv, root, binary, started, seeds):
    cpu = platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next((line.split(":", 1)[1].strip() for line in f if line.startswith("model name")), cpu)
    except OSError:
        pass
    try:
        commit = subprocess.run(["git", "-C", root, "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    except OSError:
        commit = ""
    return {"command": " ".join(["experiments/run_benchmark.py"] + [shown_arg(a, root) for a in argv]),
            "nproc": len(os.sched_getaffinity(0)), "cpu": cpu, "load_average": os.getloadavg(),
            "date": datetime.datetime.fromtimestamp(started, datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
            "duration_s": (datetime.datetime.now().timestamp() - started), "commit": commit,
            "binary": os.path.basename(binary), "seeds": seeds}


def num(x, digits=3):
    if x is None:
        return "–"
    return f"{x:.{digits}g}" if abs(x) < 1000 else f"{x:.0f}"


def counts(d):
    return ", ".join(f"{k} ×{v}" for k, v in d.items()) or "–"


def frame_cell(s):
    if s["frames_checked"] == 0:
        return "–"
    if s["frames_clean"] == s["frames_checked"]:
        return f"clean {s['frames_clean']}/{s['frames_checked']}"
    return f"**{s['frames_checked'] - s['frames_clean']} dirty** (max depth {num(s['max_depth'])})"


def case_table(summaries):
    head = ("| case | family | scale | scene size | robot | R | ratio | fits rigidly | passage r (formula) | success | "
            "median time (s) | max time (s) | peak strain | max volume error | frame check | failures (stop reason) | "
            "pruned links |")
    rows = [head, "|" + "---|" * (head.count("|") - 1)]
    for s in summaries:
        formula = f" ({s['formula']:.3f})" if s["formula"] is not None else ""
        rows.append(f"| {s['case']}{' (paper)' if s['reference'] else ''} | {s['family']} | {num(s['scale'])} | "
                    f"{num(s['scene_size'])} | {s['robot']} {s['width']:.3f} | {num(s['R'])} | "
                    f"{s['ratio']:.2f} | {'yes' if s['fits_rigidly'] else 'no'} | {s['passage_radius']:.3f}{formula} | "
                    f"{s['successes']}/{s['runs']} | {num(s['median_total_s'])} | {num(s['max_total_s'])} | "
                    f"{num(s['peak_strain'])} | {num(s['max_volume_error'])} | {frame_cell(s)} | {counts(s['failures'])} | "
                    f"{counts(s['prune_reasons'])} |")
    return rows


def failure_list(summaries):
    """Every case with failed runs: its seeds by stop reason, how many never had a connected
    roadmap, the pruned links by kind, and the command that repeats the first failed seed."""
    lines = []
    for s in summaries:
        if not s["failed"]:
            continue
        by_stop = {}
        for f in s["failed"]:
            by_stop.setdefault(f["stopped"], []).append(str(f["seed"]))
        stops = "; ".join(f"{k}: seed{'s' if len(v) > 1 else ''} {', '.join(v)}" for k, v in sorted(by_stop.items()))
        unconnected = sum(1 for f in s["failed"] if f.get("roadmap_connected") is False)
        prunes = Counter()
        for f in s["failed"]:
            prunes.update(f.get("prunes", {}))
        first = s["failed"][0]["seed"]
        lines.append(f"- **{s['case']}** ({s['successes']}/{s['runs']}): {stops}; roadmap never connected in "
                     f"{unconnected} of {len(s['failed'])}; pruned links of the failed runs: {counts(dict(sorted(prunes.items())))}. "
                     f"Repeat: `softpath run {s['config']} --seed {first}`.")
    return lines or ["- None."]


def pct(a, b):
    return f"{a}/{b} ({100 * a / b:.0f}%)" if b else "–"


def totals_list(t):
    return [f"- Success overall: {pct(t['successes'], t['runs'])}.",
            f"- Cases that fit rigidly (ratio < 1): {pct(t['rigid_successes'], t['rigid_runs'])}, of which the wide "
            f"ones (ratio ≤ 0.7): {pct(t['wide_successes'], t['wide_runs'])}; cases that must "
            f"squeeze (ratio ≥ 1): {pct(t['squeeze_successes'], t['squeeze_runs'])}; the paper's four scenes: "
            f"{pct(t['reference_successes'], t['reference_runs'])}.",
            f"- Runs over 10 s (result.json `timing.total_s` or the process's wall time): {t['over_10s']} of {t['runs']}.",
            f"- Dirty successes (goal reached with a frame node deeper in an obstacle than the contact tolerance): "
            f"{t['dirty_successes']}; runs with dirty frames in all: {t['dirty_runs']}.",
            f"- Runs that did not execute (exit code 2, crash, timeout): {t['errors']}.",
            f"- Stop reasons of the failed runs: {counts(t['failures'])}.",
            f"- Pruned links over all runs, by reason: {counts(t['prune_reasons'])}; runs whose roadmap never "
            f"connected start and goal: {t['roadmap_unconnected']}."]


def write_markdown(path, summaries, t, meta, shown):
    folder = os.path.dirname(os.path.abspath(path))
    lines = ["# Benchmark: unseen environments", "",
             "Cases of `experiments/benchmark/corpus.json` (scenes, robots and configs written by "
             "`experiments/benchmark/generate.py`; the paper's four scenes by reference to their configs), each run "
             f"for seeds {seed_text(meta['seeds'])} by `experiments/run_benchmark.py`. *ratio* is the robot's width over "
             "the narrowest passage's diameter (2 r, r measured on a grid by the generator); *scale* is the scene's "
             "factor against its family's unit-scale build, *scene size* the workspace's longest side and *R* "
             "softpath's robot size (the radius of the ball of the robot's volume), all in scene units; *time* is result.json's "
             "`timing.total_s`; *frame check* reads every written frame and tests every robot node against "
             "scene.obj (generalised winding number, exact distance), independently of the simulator: a run is "
             "clean when no node is deeper than its `resolved.contact_tolerance`. Generated configs set only "
             "the scene, the robot, start, goal, workspace and frames: the controller and the roadmap are at "
             "their defaults.", "",
             f"Command: `{meta['command']}`", "",
             f"Machine: {meta['nproc']} CPUs (nproc), {meta['cpu']}; load average {', '.join(f'{x:.2f}' for x in meta['load_average'])} "
             f"at the start; {meta['date']}; repository commit {meta['commit'] or 'unknown'}, binary `{meta['binary']}`; "
             f"the whole benchmark took {meta['duration_s'] / 60:.1f} min.", "",
             "## Cases", ""] + case_table(summaries) + ["", "## Totals", ""] + totals_list(t) + [
             "", "## Failed runs", ""] + failure_list(summaries) + ["", "## Pictures", "",
             "The scene with the robot at the start, half way and at the end (coloured by edge strain) and the path "
             "followed, from the first successful seed, else the first seed.", ""]
    for s in summaries:
        pic = shown.get(s["case"])
        if pic:
            rel = os.path.relpath(pic["path"], folder)
            lines += [f"**{s['case']}** (seed {pic['seed']}, {'goal reached' if pic['success'] else 'failed'}):", "",
                      f"![{s['case']}]({rel})", ""]
    with open(path, "w") as f:
        f.write("\n".join(lines).rstrip() + "\n")


def seed_text(seeds):
    if seeds == list(range(seeds[0], seeds[-1] + 1)) and len(seeds) > 1:
        return f"{seeds[0]}–{seeds[-1]}"
    return ", ".join(map(str, seeds))
