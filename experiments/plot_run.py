#!/usr/bin/python3
"""Figures of one `softpath run` (docs/usage.md, Output), like the paper's Fig. 1 and 5-7.

NAME.png: the obstacles (scene.obj, translucent, shaded) and the robot at several moments of
its run (frames/frame_NNNNNN.obj), coloured by time or by strain, with the path the robot finally
followed (result.json path.milestones), the earlier path estimates replaced at replans (roadmap.json
paths), the centroid's trajectory (log.csv) and start and goal. All faces are depth-sorted
together, so the robot shows through the obstacles where it is behind them.

NAME_timeseries.png: four panels over simulated time from log.csv: volume error |V - V0|/V0 (V0 from
row 0), max strain (with robot.limits.max_strain), deformation energy, and min clearance (with the
contact tolerance; steps with no obstacle near are left blank).

NAME is result.json's `name`.

Usage:
  plot_run.py OUT_DIR [--frames 0,25%,50%,75%,100%] [--out PNG_DIR] [--color-by time|strain]
              [--elev DEG] [--azim DEG] [--dpi N]

--frames picks the moments: N% is that fraction of the run's steps, a plain number a step; each
is the nearest written frame. The camera is chosen from the scene's bounding box and the start
and goal (looking across the motion, from slightly above) unless --elev or --azim is given.
PNGs go to OUT_DIR unless --out is given. Needs matplotlib and numpy (Debian: apt-get install
python3-matplotlib python3-numpy, for /usr/bin/python3). Exit code 2 on missing or unreadable
input.
"""
import argparse
import csv
import json
import math
import os
import re
import sys

FIG_SIZE = (8.0, 6.0)  # inches; at --dpi 120 a 960 x 720 PNG


class InputError(Exception):
    pass


def need(path, what):
    if not os.path.exists(path):
        raise InputError(f"missing {what}: {path}")
    return path


def read_obj(path, np):
    """Vertices (n x 3) and triangles (m x 3, 0-based) of an OBJ; polygons are fanned."""
    verts, faces = [], []
    try:
        with open(path) as f:
            for line in f:
                if line.startswith("v "):
                    verts.append(line.split()[1:4])
                elif line.startswith("f "):
                    ids = [int(tok.split("/")[0]) for tok in line.split()[1:]]
                    ids = [i - 1 if i > 0 else len(verts) + i for i in ids]
                    faces.extend([ids[0], ids[k], ids[k + 1]] for k in range(1, len(ids) - 1))
        V = np.array(verts, dtype=float).reshape(-1, 3)
        F = np.array(faces, dtype=int).reshape(-1, 3)
    except (OSError, ValueError) as e:
        raise InputError(f"cannot read {path}: {e}")
    if len(F) and (F.min() < 0 or F.max() >= len(V)):
        raise InputError(f"{path}: a face refers to a vertex that does not exist")
    return V, F


def read_log(path, np):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise InputError(f"cannot read {path}: {e}")
    columns = ["step", "t", "cx", "cy", "cz", "volume", "energy", "max_strain", "min_clearance", "target_milestone"]
    if not rows:
        raise InputError(f"{path} has no rows")
    missing = [c for c in columns if c not in rows[0]]
    if missing:
        raise InputError(f"{path}: no column {', '.join(missing)}")
    try:
        return {c: np.array([float(r[c]) for r in rows]) for c in columns}
    except ValueError as e:
        raise InputError(f"{path}: {e}")


def load_run(out_dir, np):
    if not os.path.isdir(out_dir):
        raise InputError(f"no such output directory: {out_dir}")
    try:
        with open(need(os.path.join(out_dir, "result.json"), "result.json")) as f:
            result = json.load(f)
    except ValueError as e:
        raise InputError(f"cannot read {out_dir}/result.json: {e}")
    frames_dir = os.path.join(out_dir, "frames")
    frames = {}
    if os.path.isdir(frames_dir):
        for name in os.listdir(frames_dir):
            m = re.fullmatch(r"frame_(\d+)\.obj", name)
            if m:
                frames[int(m.group(1))] = os.path.join(frames_dir, name)
    if not frames:
        raise InputError(f"no frames in {frames_dir} (run with output.frames_every > 0)")
    roadmap = None
    roadmap_path = os.path.join(out_dir, "roadmap.json")
    if os.path.exists(roadmap_path):
        try:
            with open(roadmap_path) as f:
                roadmap = json.load(f)
        except ValueError as e:
            raise InputError(f"cannot read {roadmap_path}: {e}")
    return {
        "result": result,
        "log": read_log(need(os.path.join(out_dir, "log.csv"), "log.csv"), np),
        "scene": read_obj(need(os.path.join(out_dir, "scene.obj"), "scene.obj"), np),
        "rest": read_obj(need(os.path.join(out_dir, "rest.obj"), "rest.obj"), np),
        "frames": frames,
        "roadmap": roadmap,
    }


def pick_frames(spec, frames, last_step):
    """Steps of the written frames nearest to each item of spec ('N%' or a step number)."""
    steps = sorted(frames)
    chosen = []
    for item in spec.split(","):
        item = item.strip()
        if not item:
            continue
        try:
            wanted = float(item[:-1]) / 100.0 * last_step if item.endswith("%") else float(item)
        except ValueError:
            raise InputError(f"--frames {spec!r}: {item!r} is neither N% nor a step number")
        step = min(steps, key=lambda s: abs(s - wanted))
        if step not in chosen:
            chosen.append(step)
    if not chosen:
        raise InputError(f"--frames {spec!r}: no frame chosen")
    return sorted(chosen)


def shade(normals, light, np):
    """Lambert factor in [0.35, 1] from unit normals and a unit light direction (both sides lit)."""
    return 0.35 + 0.65 * np.abs(normals @ light)


def unit_normals(tris, np):
    n = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    length = np.linalg.norm(n, axis=1, keepdims=True)
    return n / np.where(length > 0, length, 1.0)


def face_strain(V, F, V0, np):
    """Largest relative edge-length change |l - l0| / l0 of each face's three edges."""
    def lengths(P):
        return np.stack([np.linalg.norm(P[F[:, a]] - P[F[:, b]], axis=1) for a, b in ((0, 1), (1, 2), (2, 0))], axis=1)
    l, l0 = lengths(V), lengths(V0)
    return (np.abs(l - l0) / np.where(l0 > 0, l0, 1.0)).max(axis=1)


def camera(scene_V, start, goal):
    """elev, azim looking across the start-goal direction, from 25 degrees above."""
    d = [goal[i] - start[i] for i in range(3)]
    horizontal = math.hypot(d[0], d[1])
    if horizontal < 0.3 * abs(d[2]) or horizontal == 0:
        return 15.0, -60.0  # mostly vertical motion: from the side, slightly above
    heading = math.degrees(math.atan2(d[1], d[0]))
    return 25.0, heading - 55.0  # obliquely across the motion, from behind the start: walls across it show their faces


def snapshot_figure(run, args, plt, np, Poly3DCollection, out_png):
    result, log = run["result"], run["log"]
    scene_V, scene_F = run["scene"]
    rest_V, rest_F = run["rest"]
    last_step = max(int(log["step"][-1]), max(run["frames"]))
    steps = pick_frames(args.frames, run["frames"], last_step)
    dt = result.get("config", {}).get("simulation", {}).get("dt")

    def time_of(step):
        """Simulated time of a step: from log.csv, which has no row for a step that was undone
        (a limit violated, the link pruned); past its last row, dt per step."""
        if step > log["step"][-1] and isinstance(dt, (int, float)):
            return float(log["t"][-1] + (step - log["step"][-1]) * dt)
        return float(np.interp(step, log["step"], log["t"]))

    t_end = max(time_of(last_step), 1e-12)

    start = result.get("config", {}).get("robot", {}).get("start")
    goal = result.get("config", {}).get("robot", {}).get("goal")
    path = np.array(result.get("path", {}).get("milestones", []), dtype=float).reshape(-1, 3)
    if start is None or goal is None:
        start, goal = ([log["cx"][0], log["cy"][0], log["cz"][0]], [log["cx"][-1], log["cy"][-1], log["cz"][-1]])
    elev, azim = camera(scene_V, start, goal)
    elev = args.elev if args.elev is not None else elev
    azim = args.azim if args.azim is not None else azim
    # Light from the camera's side and above.
    a, e = math.radians(azim), math.radians(elev + 30.0)
    light = np.array([math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)])

    polys, colors = [], []
    if len(scene_F):
        tris = scene_V[scene_F]
        k = shade(unit_normals(tris, np), light, np)[:, None]
        rgb = np.array([0.62, 0.66, 0.72]) * k
        polys.append(tris)
        colors.append(np.hstack([rgb, np.full((len(tris), 1), 0.22)]))

    cmap = plt.get_cmap("viridis" if args.color_by == "time" else "plasma")
    robot_boxes = []
    # Strain colours run from 0 to the run's peak strain (physics.max_strain), the same in every frame.
    strain_max = result.get("physics", {}).get("max_strain") or None
    strains = {}
    for s in steps:
        V, F = read_obj(run["frames"][s], np)
        if len(V) != len(rest_V) or len(F) != len(rest_F):
            raise InputError(f"{run['frames'][s]}: not the same mesh as rest.obj")
        if args.color_by == "strain":
            strains[s] = face_strain(V, F, rest_V, np)
        robot_boxes.append(V)
        tris = V[F]
        k = shade(unit_normals(tris, np), light, np)[:, None]
        if args.color_by == "time":
            base = np.tile(cmap(time_of(s) / t_end)[:3], (len(tris), 1))
        else:
            vmax = strain_max or max(float(x.max()) for x in strains.values()) or 1.0
            base = cmap(np.clip(strains[s] / vmax, 0, 1))[:, :3]
        polys.append(tris)
        colors.append(np.hstack([base * k, np.ones((len(tris), 1))]))

    fig = plt.figure(figsize=FIG_SIZE, dpi=args.dpi)
    ax = fig.add_axes([0.0, 0.02, 0.86, 0.86], projection="3d", computed_zorder=False)
    ax.view_init(elev=elev, azim=azim)
    collection = Poly3DCollection(np.concatenate(polys), facecolors=np.concatenate(colors), edgecolors="none",
                                  linewidths=0, zorder=1)
    ax.add_collection3d(collection)

    lines = []
    if run["roadmap"] and len(run["roadmap"].get("paths", [])) > 1:
        ms = np.array(run["roadmap"]["milestones"], dtype=float)
        for k, ids in enumerate(run["roadmap"]["paths"][:-1]):
            p = ms[[i for i in ids if 0 <= i < len(ms)]]
            lines += ax.plot(p[:, 0], p[:, 1], p[:, 2], ":", color="0.45", lw=1.2, zorder=2,
                             label="earlier path estimates" if k == 0 else None)
    lines += ax.plot(log["cx"], log["cy"], log["cz"], "-", color="0.1", lw=0.8, zorder=3, label="centroid")
    if len(path):
        lines += ax.plot(path[:, 0], path[:, 1], path[:, 2], "-o", color="tab:red", lw=1.6, ms=3, zorder=4,
                         label="path followed (milestones)")
    ax.scatter(*[[start[i]] for i in range(3)], color="tab:green", s=30, depthshade=False, zorder=5, label="start")
    ax.scatter(*[[goal[i]] for i in range(3)], color="tab:blue", marker="*", s=60, depthshade=False, zorder=5,
               label="goal")

    # Equal scale on the three axes over the scene and everything the robot visited.
    pts = np.vstack([scene_V] + robot_boxes + [np.array([start, goal])] + ([path] if len(path) else []))
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = 0.03 * float((hi - lo).max() or 1.0)
    lo, hi = lo - pad, hi + pad
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(hi - lo, zoom=0.95)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    ax.tick_params(labelsize=7)

    timing, physics = result.get("timing", {}), result.get("physics", {})
    status = "success" if result.get("success") else f"failed ({result.get('stopped', '?')})"
    fig.suptitle(f"{result.get('name', '?')}: {status}, seed {result.get('seed', '?')}, "
                 f"{timing.get('steps', '?')} steps, {physics.get('simulated_time', math.nan):.3g} s simulated\n"
                 f"frames at steps {', '.join(map(str, steps))}; max strain {physics.get('max_strain', math.nan):.3g}, "
                 f"max penetration {physics.get('max_penetration', math.nan):.3g}", fontsize=9, y=0.97)
    ax.legend(loc="upper left", fontsize=7, framealpha=0.8)
    if args.color_by == "time":
        sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(0, t_end))
        label = "simulated time of the snapshot (s)"
    else:
        vmax = strain_max or max(float(x.max()) for x in strains.values()) or 1.0
        sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(0, vmax))
        label = "face strain: largest |l - l0| / l0 of its edges"
    cb = fig.colorbar(sm, cax=fig.add_axes([0.87, 0.2, 0.022, 0.55]))
    cb.set_label(label, fontsize=8)
    cb.ax.tick_params(labelsize=7)
    fig.savefig(out_png, dpi=args.dpi)
    plt.close(fig)
    return steps


def timeseries_figure(run, args, plt, np, out_png):
    result, log = run["result"], run["log"]
    t = log["t"]
    v0 = log["volume"][0]
    clearance = np.where(np.isfinite(log["min_clearance"]), log["min_clearance"], np.nan)
    cfg = result.get("config", {})
    strain_limit = cfg.get("robot", {}).get("limits", {}).get("max_strain")
    tol = result.get("resolved", {}).get("contact_tolerance")
    if not isinstance(tol, (int, float)):
        tol = cfg.get("contact", {}).get("tolerance")
        tol = tol if isinstance(tol, (int, float)) else None

    fig, axes = plt.subplots(2, 2, figsize=FIG_SIZE, dpi=args.dpi, sharex=True)
    panels = [
        (axes[0, 0], np.abs(log["volume"] - v0) / v0, "volume error |V - V0| / V0", None, None),
        (axes[0, 1], log["max_strain"], "max strain", strain_limit, "robot.limits.max_strain"),
        (axes[1, 0], log["energy"], "deformation energy", None, None),
        (axes[1, 1], clearance, "min clearance", tol, "contact tolerance"),
    ]
    away = log["target_milestone"] < 0  # returning to the last valid milestone after a failure
    for ax, y, label, limit, limit_label in panels:
        ax.plot(t, y, lw=1.0, color="tab:blue")
        if limit is not None:
            ax.axhline(limit, color="tab:red", ls="--", lw=0.9, label=f"{limit_label} {limit:.3g}")
            ax.legend(fontsize=7, loc="best")
        if away.any():
            ax.fill_between(t, 0, 1, where=away, color="tab:orange", alpha=0.15, transform=ax.get_xaxis_transform(),
                            label="back to last valid milestone")
        ax.set_title(label, fontsize=9)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("simulated time (s)", fontsize=8)
    status = "success" if result.get("success") else f"failed ({result.get('stopped', '?')})"
    fig.suptitle(f"{result.get('name', '?')}: {status}, seed {result.get('seed', '?')}, "
                 f"replans {result.get('path', {}).get('replans', '?')}", fontsize=10)
    fig.tight_layout()
    fig.savefig(out_png, dpi=args.dpi)
    plt.close(fig)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="\n\n".join(__doc__.split("\n\n")[1:]))
    ap.add_argument("out_dir", metavar="OUT_DIR", help="the output directory of one softpath run")
    ap.add_argument("--frames", default="0,25%,50%,75%,100%", help="moments to draw (default 0,25%%,50%%,75%%,100%%)")
    ap.add_argument("--out", metavar="PNG_DIR", help="folder for the PNGs (default OUT_DIR)")
    ap.add_argument("--color-by", choices=["time", "strain"], default="time", help="robot colour (default time)")
    ap.add_argument("--elev", type=float, help="camera elevation in degrees (default: from the scene)")
    ap.add_argument("--azim", type=float, help="camera azimuth in degrees (default: from the scene)")
    ap.add_argument("--dpi", type=int, default=120, help="PNG resolution (default 120: 960 x 720 pixels)")
    args = ap.parse_args(argv)
    try:
        import numpy as np
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from mpl_toolkits.mplot3d.art3d import Poly3DCollection
    except ImportError as e:
        print(f"plot_run.py: needs matplotlib and numpy ({e}); Debian: apt-get install python3-matplotlib "
              "python3-numpy", file=sys.stderr)
        return 2
    try:
        if args.dpi < 10:
            raise InputError("--dpi must be at least 10")
        out = args.out or args.out_dir
        run = load_run(args.out_dir, np)
        if not os.path.isdir(out):
            os.makedirs(out)
        name = re.sub(r"[^A-Za-z0-9_.-]", "_", str(run["result"].get("name", "run")))
        snapshot = os.path.join(out, f"{name}.png")
        series = os.path.join(out, f"{name}_timeseries.png")
        steps = snapshot_figure(run, args, plt, np, Poly3DCollection, snapshot)
        timeseries_figure(run, args, plt, np, series)
    except (InputError, OSError) as e:
        print(f"plot_run.py: {e}", file=sys.stderr)
        return 2
    print(f"wrote {snapshot} (frames at steps {', '.join(map(str, steps))}) and {series}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
