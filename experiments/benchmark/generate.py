#!/usr/bin/python3
"""Writes the benchmark corpus: scene meshes, robot meshes, one config per case and corpus.json.

Usage: generate.py [--out DIR] [--cases NAME,...] [--grid-step H]

The cases span scales: passages of radius 0.28 to 2.7, scenes 3.6 to 48 units across, robots of R
0.34 to 2.4 (R: softpath's characteristic radius, recorded per case), with pairs of the same
scene at two scales (families.scaled); robots 0.4-0.7 of the passage in bent ducts and clutter,
0.8-0.9, and squeezes of 1.05-1.36; roadmap-hard scenes (a large pot with an inward funnel and
tube, a slot in a 48 x 48 plate, a long thin diagonal tube, a 3 x 3 two-level maze). Start and
goal clear the obstacles by 1.2 robot half-widths.

Into DIR (default experiments/benchmark): scenes/NAME.obj (the obstacles: closed, outward parts)
and scenes/NAME.yaml (the case's config: scene, robot, start, goal, workspace, frames; no
controller or roadmap keys), robots/NAME_KIND.obj for mesh robots, and corpus.json. The paper's
four scenes are cases by reference to their configs in experiments/. Every case's narrowest
passage (the radius of the largest ball that travels from start to goal) is computed on a grid
(passage.py; its step between r/12 and r/8 of the passage, coarser only to keep at most
MAX_GRID_POINTS, over the workspace or the scene's measure_box) and checked against the family's
formula where it has one; the robot is sized from it: width = ratio x 2 x radius. Deterministic:
the same arguments give the same files.
"""
import argparse
import json
import os
import re
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import families  # noqa: E402
import meshes  # noqa: E402
import passage  # noqa: E402
import reference  # noqa: E402
import robots  # noqa: E402

EXPERIMENTS = os.path.dirname(HERE)
GRID_STEP = 0.05
MAX_GRID_POINTS = 12_000_000  # the grid step grows (past a twelfth of the passage) to stay below this
CLEARANCE = 1.2  # start and goal clear the obstacles by this many robot half-widths
FRAMES_EVERY = 20

# name: (scene builder, robot kind, width / passage diameter)
CASES = {
    "duct_l": (families.duct_l, "capsule", 1.15),
    "duct_z": (families.duct_z, "peanut", 1.10),
    "duct_u": (families.duct_u, "capsule", 0.90),
    "chicane": (families.chicane, "ball", 1.20),
    "slot": (families.slot, "ball", 1.25),
    "sieve": (families.sieve, "ellipsoid", 0.90),
    "constriction": (families.constriction, "ellipsoid", 1.15),
    "funnel": (families.funnel, "ball", 1.30),
    "bug_trap": (families.bug_trap, "ball", 1.05),
    "maze": (families.maze, "ball", 0.85),
    "clutter": (lambda: families.clutter(seed=3), "capsule", 0.85),
    "helix": (families.helix, "peanut", 0.80),
    "s_bend": (families.s_bend, "peanut", 1.20),
    "stunnel": (lambda: reference.parasol("STunnel_env.obj", ((-3.5, -2.9, -7.2), (3.5, 2.15, 7.2)),
                                          (0, 0, 6), (0, 0, -6)), "ellipsoid", 1.10),
}
S = families.scaled
# Other scales and shapes: passage radii from 0.3 to 3, scenes from 5 to 50 units, robots of R 0.3
# to 2; wide rigid fits (0.4-0.7) in bent ducts and clutter, tight squeezes (1.0-1.3), harder
# roadmaps (a large bug trap, a slot in a large plate, a long thin tube, a 3 x 3 maze). Pairs of
# the same scene at two scales: elbow_capsule / elbow_capsule_x5, constriction / constriction_x3,
# chicane / chicane_x3, funnel / funnel_x06, duct_l / duct_l_x3.
CASES.update({
    "tunnel_l_ball15": (lambda: S(families.tunnel_l(), 5.0), "ball", 0.60),
    "tunnel_l_ball10": (lambda: S(families.tunnel_l(), 5.0), "ball", 0.40),
    "elbow_capsule": (families.elbow, "capsule_l6", 0.55),
    "elbow_capsule_x5": (lambda: S(families.elbow(), 5.0), "capsule_l6", 0.55),
    "elbow_tight": (lambda: families.elbow(radius=0.5, bend=1.25, legs=(3.0, 3.0), end_offset=1.25, bulb=0.8),
                    "capsule_l4", 1.10),
    "duct_u_wide": (lambda: S(families.duct_u(), 2.0), "capsule_l4", 0.60),
    "duct_z_wide": (lambda: S(families.duct_z_wide(), 1.5), "ellipsoid", 0.60),
    "helix_wide": (lambda: S(families.helix(radius=0.8, helix_radius=2.0, pitch=3.0, samples=48, sides=12), 2.0),
                   "ball_s1", 0.55),
    "clutter_wide": (lambda: families.clutter(seed=5, count=24, inner=8.0, wall=0.5, height=12.0, band=(3.0, 9.0),
                                              sizes=(1.0, 2.6), lift=2.2, expected=1.5), "ball_s3", 0.60),
    "clutter_small": (lambda: S(families.clutter(seed=11, count=14, inner=2.4, wall=0.25, height=5.0, band=(1.5, 3.5),
                                                 sizes=(0.4, 0.9), expected=0.35), 1.0), "ball_s1", 1.10),
    "bug_trap_funnel": (families.funnel_trap, "ball", 1.05),
    "bug_trap_funnel_rev": (lambda: S(families.funnel_trap(reverse=True), 0.5), "peanut", 1.10),
    "slot_plate": (lambda: families.slot_plate(size=(48.0, 48.0), at=(30.0, 18.0)), "ball_s3", 1.10),
    "long_tube": (lambda: families.long_tube(bulb=0.6, end_offset=0.6), "ball_s1", 1.05),
    "maze_3x3": (lambda: S(families.maze(cells=(3, 3), corridor=1.0, level_height=1.0, seed=4, entry=(0, 0), drop=(2, 2),
                                         exit=(0, 2)), 0.7), "peanut", 1.10),
    "constriction_x3": (lambda: S(families.constriction(), 3.0), "ellipsoid", 1.15),
    "chicane_x3": (lambda: S(families.chicane(), 3.0), "ball", 1.20),
    "funnel_x06": (lambda: S(families.funnel(), 0.6), "ball_s1", 1.30),
    "s_bend_x3": (lambda: S(families.s_bend(), 3.0), "peanut", 1.20),
    "duct_l_x3": (lambda: S(families.duct_l(), 3.0), "capsule_l4", 1.10),
    "sieve_x06": (lambda: S(families.sieve(), 0.6), "ellipsoid", 1.15),
})
REFERENCES = ["ball_in_cup", "many_spheres", "walls_with_holes", "tunnel"]


def measure(scene, h, box):
    """Narrowest passage on the grid over `box`, the cap doubled until the result is below it."""
    cap = 1.3 * (scene.formula or scene.notes.get("expected_radius", 0.5))
    while True:
        r, cs, cg = passage.narrowest_passage(scene.mesh, box, scene.start, scene.goal, h, cap)
        if r < cap - 1e-6:
            return r, cs, cg
        cap *= 2


def grid_step(scene, h):
    """The grid step: h, kept between a twelfth and an eighth of the expected radius (the error is
    within the step, so it stays a fixed fraction of the passage at every scale), or coarser so that
    the measured box (the workspace, or the scene's measure_box) has at most MAX_GRID_POINTS. An h
    coarser than the default GRID_STEP is taken as asked (quick runs), only raised to r / 12."""
    r = scene.formula or scene.notes.get("expected_radius", 0.5)
    h = max(min(h, round(r / 8, 3)) if h <= GRID_STEP else h, round(r / 12, 3))
    lo, hi = scene.notes.get("measure_box", scene.workspace)
    volume = float(np.prod(np.subtract(hi, lo)))
    if volume / h ** 3 > MAX_GRID_POINTS:
        h = float(np.ceil((volume / MAX_GRID_POINTS) ** (1 / 3) * 1000) / 1000)
    return h


def passage_record(scene, h):
    """The measured passage and its record."""
    h = grid_step(scene, h)
    box = scene.notes.get("measure_box", scene.workspace)
    r, cs, cg = measure(scene, h, box)
    rec = {"radius": _f(r), "grid_step": h, "formula": None if scene.formula is None else _f(scene.formula),
           "formula_rule": scene.formula_note or None, "agrees_with_formula": None,
           "grid_clearance_start": _f(cs), "grid_clearance_goal": _f(cg)}
    if "measure_box" in scene.notes:
        rec["measure_box"] = [_v(scene.notes["measure_box"][0]), _v(scene.notes["measure_box"][1])]
    if scene.formula is not None:
        rec["agrees_with_formula"] = bool(abs(r - scene.formula) <= h)
    return rec, r


def check_clearance(name, scene, point, width, half_length, axis):
    """The robot, as balls of its half-width along its axis, clears the obstacles at `point`."""
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    reach = max(half_length - width / 2, 0.0)
    for t in np.linspace(-reach, reach, 5):
        c = passage.exact_clearance(scene.mesh, np.asarray(point) + t * a)
        if c < width / 2 * CLEARANCE:
            raise SystemExit(f"{name}: the robot does not clear the obstacles at {point} (clearance {c:.3f} "
                             f"at offset {t:.2f}, half-width {width / 2:.3f})")


def yaml_value(x):
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, (list, tuple)):
        return "[" + ", ".join(yaml_value(v) for v in x) + "]"
    if isinstance(x, dict):
        return "{" + ", ".join(f"{k}: {yaml_value(v)}" for k, v in x.items()) + "}"
    if isinstance(x, (float, np.floating)):
        return f"{round(float(x), 6):g}" if abs(x) >= 1e-4 or x == 0 else f"{float(x):.6g}"
    return str(x)


def write_config(path, name, scene, obstacle_paths, shape, comment):
    lines = [f"# {line}" for line in comment] + [
        f"name: bench_{name}", "seed: 1",
        f"workspace: {{min: {yaml_value(scene.workspace[0])}, max: {yaml_value(scene.workspace[1])}}}",
        "obstacles:"] + [f"  - mesh: {p}" for p in obstacle_paths] + [
        "robot:", "  shape:"] + [f"    {k}: {yaml_value(v)}" for k, v in shape.items()] + [
        f"  start: {yaml_value(scene.start)}", f"  goal: {yaml_value(scene.goal)}",
        "output:", f"  frames_every: {FRAMES_EVERY}"]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def write_case_files(name, scene, shape, scenes_dir, summary):
    """The scene's OBJ (unless it is an existing file) and the case's config; their paths."""
    if scene.notes.get("mesh_file"):
        obstacle = os.path.relpath(scene.notes["mesh_file"], scenes_dir)
    else:
        obstacle = f"{name}.obj"
        meshes.write_obj(os.path.join(scenes_dir, obstacle), scene.mesh,
                         f"benchmark scene {name}: family {scene.family}, written by experiments/benchmark/generate.py\n"
                         f"{len(scene.mesh[1])} triangles; closed outward parts (overlaps allowed)")
    config = os.path.join(scenes_dir, f"{name}.yaml")
    write_config(config, name, scene, [obstacle], shape,
                 [f"Benchmark case {name} (family {scene.family}), written by experiments/benchmark/generate.py:",
                  summary + " Controller and roadmap keys at their defaults."])
    return obstacle, config


def generated_case(name, out, h):
    build, kind, ratio = CASES[name]
    scene = build()
    defects = meshes.closure_defects(scene.mesh)
    if defects != (0, 0):
        raise SystemExit(f"{name}: the scene mesh is not closed ({defects[0]} unmatched edges, {defects[1]} degenerate faces)")
    scene.start, scene.goal = tuple(map(float, scene.start)), tuple(map(float, scene.goal))
    rec, r = passage_record(scene, h)
    width = ratio * 2 * r
    shape, info = robots.robot(kind, width, scene.axis, os.path.join(out, "robots"), f"{name}_{kind}")
    for p, axis in ((scene.start, scene.axis), (scene.goal, scene.notes.get("goal_axis", scene.axis))):
        check_clearance(name, scene, p, width, info["half_length"], axis)
    scenes_dir = os.path.join(out, "scenes")
    if "mesh" in shape:
        shape = {"mesh": os.path.relpath(shape["mesh"], scenes_dir)}
    obstacle, config = write_case_files(name, scene, shape, scenes_dir,
                                        f"narrowest passage radius {rec['radius']:.4f} (grid step {rec['grid_step']}), "
                                        f"{kind} of width {width:.4f} ({ratio:.2f} x the passage's diameter).")
    robot = {"shape": kind, "width": _f(width), "width_rule": WIDTH_RULES[kind], "half_length": _f(info["half_length"]),
             "R": _f(info["R"]), "triangles": info["triangles"]}
    if "measured_width" in info:
        robot["measured_width"] = _f(info["measured_width"])
        robot["mesh"] = os.path.relpath(os.path.join(scenes_dir, shape["mesh"]), out)
    return entry(name, scene.family, scene.params, os.path.relpath(config, out),
                 [os.path.relpath(os.path.join(scenes_dir, obstacle), out)], len(scene.mesh[1]), scene, rec, robot, r,
                 reference=False)


WIDTH_RULES = {"ball": "diameter", "ball_s1": "diameter", "ball_s3": "diameter", "capsule": "diameter",
               "capsule_l4": "diameter", "capsule_l6": "diameter",
               "ellipsoid": "middle axis x 2 (semi-axes 1.5 b, b, 0.75 b)",
               "peanut": "widest cross-section across the long axis (lobe diameter)"}


def reference_case(name, out, h):
    config = os.path.join(EXPERIMENTS, f"{name}.yaml")
    scene, robot = reference.paper_scene(config)
    rec, r = passage_record(scene, h)
    obstacles = [os.path.relpath(p, out) for p in scene.notes["mesh_files"]]
    return entry(name, scene.family, scene.params, os.path.relpath(config, out), obstacles, len(scene.mesh[1]),
                 scene, rec, robot, r, reference=True)


def entry(name, family, params, config, scene_files, triangles, scene, rec, robot, r, reference):
    ratio = robot["width"] / (2 * r)
    return {"name": name, "env": name, "family": family, "reference": reference, "config": config,
            "obstacle_files": scene_files, "obstacle_triangles": triangles, "params": _clean(params),
            "workspace": {"min": _v(scene.workspace[0]), "max": _v(scene.workspace[1])},
            "start": _v(scene.start), "goal": _v(scene.goal), "narrowest_passage": rec, "robot": robot,
            "ratio": _f(ratio), "fits_rigidly": bool(ratio < 1.0), "scale": _f(params.get("scale", 1.0)),
            "scene_size": _f(max(np.subtract(scene.workspace[1], scene.workspace[0]))),
            "start_goal_distance_R": _f(np.linalg.norm(np.subtract(scene.goal, scene.start)) / robot["R"])}


def _f(x):
    return round(float(x), 5)


def _v(p):
    return [_f(x) for x in p]


def _clean(x):
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple, np.ndarray)):
        return [_clean(v) for v in x]
    if isinstance(x, (float, np.floating)):
        return _f(x)
    if isinstance(x, np.integer):
        return int(x)
    return x


def compact_json(data):
    """JSON indented by one space, with lists of numbers kept on one line."""
    text = json.dumps(data, indent=1)
    return re.sub(r"\[\s+([-0-9.e, \n]+?)\s+\]", lambda m: "[" + ", ".join(x.strip() for x in m.group(1).split(",")) + "]", text)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=HERE, help="output folder (default experiments/benchmark)")
    ap.add_argument("--cases", help="comma-separated case names (default: all)")
    ap.add_argument("--grid-step", type=float, default=GRID_STEP, help=f"grid step h (default {GRID_STEP})")
    args = ap.parse_args(argv)
    names = REFERENCES + list(CASES)
    chosen = args.cases.split(",") if args.cases else names
    unknown = [n for n in chosen if n not in names]
    if unknown:
        ap.error(f"unknown case(s) {', '.join(unknown)}; known: {', '.join(names)}")
    out = os.path.abspath(args.out)
    for d in ("scenes", "robots"):
        os.makedirs(os.path.join(out, d), exist_ok=True)
    cases = []
    for name in [n for n in names if n in chosen]:
        case = reference_case(name, out, args.grid_step) if name in REFERENCES else generated_case(name, out, args.grid_step)
        p = case["narrowest_passage"]
        print(f"{name}: {case['family']}, {case['obstacle_triangles']} triangles, passage radius {p['radius']:.4f}"
              f" (formula {p['formula']}), {case['robot']['shape']} width {case['robot']['width']:.4f},"
              f" ratio {case['ratio']:.3f}", file=sys.stderr, flush=True)
        cases.append(case)
    corpus = {"generator": "experiments/benchmark/generate.py", "grid_step": args.grid_step, "cases": cases}
    with open(os.path.join(out, "corpus.json"), "w") as f:
        f.write(compact_json(corpus) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
