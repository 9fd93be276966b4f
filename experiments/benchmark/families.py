"""Procedural scene families of the benchmark.

Each family is a function of its parameters returning a Scene: the obstacle mesh (closed parts,
outward), the workspace box, start and goal, the direction the robot first moves in (elongated
robots are laid along it), and the passage radius the family's geometry implies (None when it
has no formula). Lengths are in scene units; the first families have passages about 1 across,
`scaled` and the later families make other scales.
"""
from dataclasses import dataclass, field

import numpy as np

import meshes


@dataclass
class Scene:
    family: str
    params: dict
    mesh: tuple
    workspace: tuple
    start: tuple
    goal: tuple
    axis: tuple
    formula: float = None
    formula_note: str = ""
    notes: dict = field(default_factory=dict)


def _segment_box(p, q, s):
    p, q = np.asarray(p, float), np.asarray(q, float)
    return np.minimum(p, q) - s / 2, np.maximum(p, q) + s / 2


def duct(kind, block, waypoints, side, chambers=(), margin=2.5, start_lift=1.4, goal_drop=1.4):
    """A solid block with a square channel of width `side` carved along axis-aligned waypoints
    (the first above the block, the last below it or inside a carved chamber)."""
    paint = [(block[0], block[1], True)]
    paint += [(*_segment_box(p, q, side), False) for p, q in zip(waypoints[:-1], waypoints[1:])]
    paint += [(lo, hi, False) for lo, hi in chambers]
    mesh = meshes.painted_solid(paint, bounds=(np.array(block[0]) - 1, np.array(block[1]) + 1))
    (x0, y0, z0), (x1, y1, z1) = block
    top = np.array(waypoints[0], float)
    start = (top[0], top[1], z1 + start_lift)
    if chambers:
        lo, hi = chambers[-1]
        goal = tuple((np.asarray(lo) + np.asarray(hi)) / 2)
        ws = ((x0, y0, z0), (x1, y1, z1 + margin))
    else:
        end = waypoints[-1]
        goal = (end[0], end[1], z0 - goal_drop)
        ws = ((x0, y0, z0 - margin), (x1, y1, z1 + margin))
    params = {"kind": kind, "block": [list(block[0]), list(block[1])], "waypoints": [list(w) for w in waypoints],
              "side": side, "chambers": [[list(lo), list(hi)] for lo, hi in chambers]}
    return Scene("duct", params, mesh, ws, start, tuple(goal), (0, 0, -1), side / 2,
                 "half the channel width")


def duct_l():
    return duct("L", ((0, 0, 0), (6.4, 3, 4.5)), [(1.4, 1.5, 5.5), (1.4, 1.5, 1.5), (3.6, 1.5, 1.5)], 1.0,
                chambers=[((3.4, 0.3, 0.3), (6.0, 2.7, 2.7))])


def duct_z():
    return duct("Z", ((0, 0, 0), (6, 3, 4)), [(1.5, 1.5, 5), (1.5, 1.5, 2), (4.5, 1.5, 2), (4.5, 1.5, -1)], 1.0)


def duct_u():
    return duct("U", ((0, 0, 0), (6.4, 3, 4.6)), [(1.4, 1.5, 5.6), (1.4, 1.5, 1.2), (4.7, 1.5, 1.2), (4.7, 1.5, 2.6)],
                1.0, chambers=[((3.4, 0.3, 2.2), (6.0, 2.7, 4.0))])


def chicane(gap=1.0, spacing=1.2, baffles=3, thickness=0.3, inner=(2.4, 2.0), wall=0.3):
    """A vertical square duct with baffles from alternate sides, each leaving a gap along one wall."""
    X, Y = inner[0] + 2 * wall, inner[1] + 2 * wall
    z_first = 1.0
    H = 2 * z_first + baffles * thickness + (baffles - 1) * spacing
    paint = [((0, 0, 0), (X, Y, H), True), ((wall, wall, -1), (X - wall, Y - wall, H + 1), False)]
    for b in range(baffles):
        z = z_first + b * (thickness + spacing)
        x_lo, x_hi = (wall, X - wall - gap) if b % 2 == 0 else (wall + gap, X - wall)
        paint.append(((x_lo, wall, z), (x_hi, Y - wall, z + thickness), True))
    mesh = meshes.painted_solid(paint, bounds=((-1, -1, -1), (X + 1, Y + 1, H + 1)))
    params = {"gap": gap, "spacing": spacing, "baffles": baffles, "thickness": thickness, "inner": list(inner),
              "wall": wall}
    ws = ((0, 0, -2.2), (X, Y, H + 2.2))
    return Scene("chicane", params, mesh, ws, (X / 2, Y / 2, H + 1.2), (X / 2, Y / 2, -1.2), (0, 0, -1),
                 min(gap, spacing) / 2, "half the smaller of baffle gap and baffle spacing")


def plate(holes, size, z=2.2, thickness=0.4, family="sieve", below=2.2, above=2.2):
    """A plate across the workspace with rectangular holes [(cx, cy, wx, wy), ...]."""
    paint = [((0, 0, z), (size[0], size[1], z + thickness), True)]
    paint += [((cx - wx / 2, cy - wy / 2, z - 1), (cx + wx / 2, cy + wy / 2, z + thickness + 1), False)
              for cx, cy, wx, wy in holes]
    mesh = meshes.painted_solid(paint, bounds=((-1, -1, z - 1), (size[0] + 1, size[1] + 1, z + thickness + 1)))
    ws = ((0, 0, z - below - 0.6), (size[0], size[1], z + thickness + above + 0.6))
    c = (size[0] / 2, size[1] / 2)
    start, goal = (c[0], c[1], z + thickness + above - 0.4), (c[0], c[1], z - below + 0.4)
    widest = max(min(wx, wy) for _, _, wx, wy in holes)
    params = {"holes": [list(h) for h in holes], "size": list(size), "z": z, "thickness": thickness}
    return Scene(family, params, mesh, ws, start, goal, (0, 0, -1), widest / 2,
                 "half the smaller side of the widest hole")


def slot():
    return plate([(2.0, 2.0, 1.0, 2.6)], (4, 4), family="slot")


def sieve():
    return plate([(1.0, 1.5, 0.6, 0.6), (2.5, 1.5, 0.8, 0.8), (4.0, 1.5, 1.0, 1.0)], (5, 3), family="sieve")


def container(cavity, outer_radius, height, segments=32):
    """A closed cylindrical container about +z, as three closed outward parts: the wall (a solid
    of revolution between the cavity's (r, z) profile, listed from bottom to top, and
    `outer_radius`, run on into the lid and the floor) and a lid and a floor of revolution. The
    parts overlap and share no vertex, so a loader that welds equal vertices keeps them apart."""
    (r0, floor), (r1, top) = cavity[0], cavity[-1]
    run = 0.5 * min(floor, height - top)
    inner = [(r0, floor - run)] + list(cavity) + [(r1, top + run)]
    wall = [(outer_radius, floor - run), (outer_radius, top + run)] + inner[::-1]
    lid = [(0.0, top), (outer_radius, top), (outer_radius, height), (0.0, height)]
    bottom = [(0.0, 0.0), (outer_radius, 0.0), (outer_radius, floor), (0.0, floor)]
    return meshes.merge([meshes.revolve(p, segments) for p in (wall, lid, bottom)])


def _axial_scene(family, params, mesh, half_width, z_range, start_z, goal_z, formula, note):
    ws = ((-half_width, -half_width, z_range[0]), (half_width, half_width, z_range[1]))
    return Scene(family, params, mesh, ws, (0.0, 0.0, start_z), (0.0, 0.0, goal_z), (0, 0, -1), formula, note)


def constriction(neck=0.5, neck_length=0.6, taper=0.8, cavity=1.6, wall=0.3, height=6.6, segments=32):
    """A closed pipe (end caps) with a neck half way: two chambers joined by cones and a short
    cylinder of radius `neck`."""
    zc = height / 2
    n0, n1 = zc - neck_length / 2, zc + neck_length / 2
    top, floor = height - wall, wall
    prof = [(cavity, floor), (cavity, n0 - taper), (neck, n0), (neck, n1), (cavity, n1 + taper), (cavity, top)]
    mesh = container(prof, cavity + wall, height, segments)
    params = {"neck": neck, "neck_length": neck_length, "taper": taper, "cavity": cavity, "wall": wall,
              "height": height, "segments": segments}
    return _axial_scene("constriction", params, mesh, cavity + wall + 0.3, (-0.5, height + 0.5), top - 1.1,
                        floor + 1.0, neck * np.cos(np.pi / segments), "neck radius x cos(pi / segments)")


def funnel(spout=0.5, spout_length=0.8, cone_top=5.0, cavity=1.7, wall=0.3, height=6.6, segments=32):
    """A closed container whose upper chamber narrows as a cone into a spout that opens abruptly
    into the lower chamber."""
    top, floor = height - wall, wall
    s1 = 3.4
    s0 = s1 - spout_length
    prof = [(cavity, floor), (cavity, s0), (spout, s0), (spout, s1), (cavity, cone_top), (cavity, top)]
    mesh = container(prof, cavity + wall, height, segments)
    params = {"spout": spout, "spout_length": spout_length, "cone_top": cone_top, "cavity": cavity, "wall": wall,
              "height": height, "segments": segments}
    return _axial_scene("funnel", params, mesh, cavity + wall + 0.3, (-0.5, height + 0.5), top - 0.9, floor + 1.0,
                        spout * np.cos(np.pi / segments), "spout radius x cos(pi / segments)")


def bug_trap(neck=0.5, neck_wall=0.2, neck_length=1.5, radius=2.0, height=3.8, wall=0.3, segments=32):
    """A closed pot whose only opening is a tube pointing inwards from its lid; the robot starts
    inside, on the floor between the tube and the side wall, and leaves through the tube."""
    R, H, w = radius, height, wall
    prof = [(0.0, 0.0), (R, 0.0), (R, H), (neck, H), (neck, H - neck_length), (neck + neck_wall, H - neck_length),
            (neck + neck_wall, H - w), (R - w, H - w), (R - w, w), (0.0, w)]
    mesh = meshes.revolve(prof, segments)
    params = {"neck": neck, "neck_wall": neck_wall, "neck_length": neck_length, "radius": radius, "height": height,
              "wall": wall, "segments": segments}
    # Off the axis, under the lid, the goal straight above: the straight line hits the lid.
    start = (R - w - 0.7, 0.0, w + 0.75)
    return Scene("bug_trap", params, mesh, ((-R - 0.4, -R - 0.4, -0.5), (R + 0.4, R + 0.4, H + 2.5)),
                 start, (start[0], 0.0, H + 1.5), (0, 0, 1), neck * np.cos(np.pi / segments),
                 "neck radius x cos(pi / segments)")


def _spanning_tree(cells, rng):
    """Edges of a random depth-first spanning tree over a cells[0] x cells[1] grid."""
    seen, stack, edges = {(0, 0)}, [(0, 0)], []
    while stack:
        i, j = stack[-1]
        nxt = [(i + di, j + dj) for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1))
               if 0 <= i + di < cells[0] and 0 <= j + dj < cells[1] and (i + di, j + dj) not in seen]
        if not nxt:
            stack.pop()
            continue
        n = nxt[rng.integers(len(nxt))]
        seen.add(n)
        edges.append(((i, j), n))
        stack.append(n)
    return edges


def maze(cells=(3, 2), corridor=1.0, wall=0.25, level_height=1.2, seed=7, entry=(0, 0), drop=(2, 1), exit=(0, 1)):
    """Two stacked grid mazes (random spanning trees of the cells, fixed seed): in through the roof
    above `entry` on the upper level, down through the middle floor at `drop`, out through the
    bottom floor under `exit`."""
    rng = np.random.default_rng(seed)
    p = corridor + wall
    X, Y = cells[0] * p + wall, cells[1] * p + wall
    z_level = [wall, 2 * wall + level_height]
    H = 3 * wall + 2 * level_height
    cell_box = lambda c, z: ((c[0] * p + wall, c[1] * p + wall, z), ((c[0] + 1) * p, (c[1] + 1) * p, z + level_height))
    paint = [((0, 0, 0), (X, Y, H), True)]
    trees = []
    for z in z_level:
        tree = _spanning_tree(cells, rng)
        trees.append([[list(a), list(b)] for a, b in tree])
        for a, b in tree:
            (lo_a, hi_a), (lo_b, hi_b) = cell_box(a, z), cell_box(b, z)
            paint.append((np.minimum(lo_a, lo_b), np.maximum(hi_a, hi_b), False))
    hole = lambda c, z0, z1: ((c[0] * p + wall, c[1] * p + wall, z0), ((c[0] + 1) * p, (c[1] + 1) * p, z1), False)
    paint += [hole(entry, H - wall - 0.1, H + 1), hole(drop, z_level[0] + 0.1, z_level[1] + 0.1),
              hole(exit, -1, wall + 0.1)]
    mesh = meshes.painted_solid(paint, bounds=((-1, -1, -1), (X + 1, Y + 1, H + 1)))
    centre = lambda c: ((c[0] + 0.5) * p + wall / 2, (c[1] + 0.5) * p + wall / 2)
    params = {"cells": list(cells), "corridor": corridor, "wall": wall, "level_height": level_height, "seed": seed,
              "entry": list(entry), "drop": list(drop), "exit": list(exit), "trees": trees}
    return Scene("maze", params, mesh, ((0, 0, -2.3), (X, Y, H + 2.3)), (*centre(entry), H + 1.3),
                 (*centre(exit), -1.3), (0, 0, -1), min(corridor, level_height) / 2, "half the corridor width")


def clutter(seed, count=10, inner=3.0, wall=0.3, height=6.0, band=(1.8, 4.2), sizes=(0.5, 1.2), lift=1.1,
            expected=None):
    """A vertical square duct whose middle band is cluttered with random boxes (separate closed
    parts, possibly overlapping each other and the walls). Start and goal are `lift` above and
    below the duct; `expected` (the passage radius one expects, unknown beforehand) only sets the
    grid step and the first distance cap of the measurement."""
    rng = np.random.default_rng(seed)
    X = inner + 2 * wall
    parts = [meshes.painted_solid([((0, 0, 0), (X, X, height), True), ((wall, wall, -1), (X - wall, X - wall, height + 1), False)],
                                  bounds=((-1, -1, -1), (X + 1, X + 1, height + 1)))]
    boxes = []
    for _ in range(count):
        size = rng.uniform(*sizes, 3)
        lo = np.array([rng.uniform(wall, X - wall - size[0]), rng.uniform(wall, X - wall - size[1]),
                       rng.uniform(band[0], band[1] - size[2])])
        boxes.append([np.round(lo, 3).tolist(), np.round(lo + size, 3).tolist()])
        parts.append(meshes.box(*boxes[-1]))
    params = {"seed": seed, "count": count, "inner": inner, "wall": wall, "height": height, "band": list(band),
              "sizes": list(sizes), "boxes": boxes}
    scene = Scene("clutter", params, meshes.merge(parts), ((0, 0, -0.9 - lift), (X, X, height + lift + 0.9)),
                  (X / 2, X / 2, height + lift), (X / 2, X / 2, -lift), (0, 0, -1))
    if expected is not None:
        scene.notes["expected_radius"] = expected
    return scene


def _arc_point(points, s):
    """The point at arc length s along a polyline, and the unit tangent there."""
    seg = np.diff(points, axis=0)
    cum = np.concatenate([[0], np.cumsum(np.linalg.norm(seg, axis=1))])
    i = int(np.clip(np.searchsorted(cum, s) - 1, 0, len(seg) - 1))
    t = seg[i] / np.linalg.norm(seg[i])
    return points[i] + t * (s - cum[i]), t, cum[-1]


def _tube_scene(family, params, curve, radii, wall, sides, end_offset, formula, note):
    mesh = meshes.closed_tube(curve, radii, wall, sides)
    start, t0, length = _arc_point(curve, end_offset)
    goal, t1, _ = _arc_point(curve, length - end_offset)
    lo, hi = mesh[0].min(axis=0) - 0.4, mesh[0].max(axis=0) + 0.4
    params = dict(params, wall=wall, sides=sides, length=round(float(length), 4))
    scene = Scene(family, params, mesh, (tuple(lo), tuple(hi)), tuple(start), tuple(goal), tuple(t0), formula, note)
    scene.notes["goal_axis"] = tuple(t1)
    return scene


def helix(radius=0.55, helix_radius=1.5, pitch=2.4, turns=0.8, samples=40, wall=0.25, sides=10):
    """A helical tube closed at both ends (polygonal cross-section); the robot starts inside near one
    end and goes to the other."""
    th = np.linspace(0, 2 * np.pi * turns, samples)
    curve = np.c_[helix_radius * np.cos(th), helix_radius * np.sin(th), pitch * th / (2 * np.pi)]
    params = {"radius": radius, "helix_radius": helix_radius, "pitch": pitch, "turns": turns, "samples": samples}
    return _tube_scene("helix", params, curve, np.full(samples, radius), wall, sides, 0.9,
                       radius * np.cos(np.pi / sides), "tube inradius: radius x cos(pi / sides)")


def s_bend(radius=0.5, bulb=1.1, amplitude=0.8, length=6.4, ends=1.4, taper=0.8, samples=60, wall=0.25, sides=12):
    """A tube along one period of a sine (an S bend) between two wide closed bulbs; the robot starts
    in one bulb and goes to the other."""
    z = np.linspace(-ends, length + ends, samples)
    t = np.clip(z / length, 0, 1)
    curve = np.c_[amplitude * np.sin(2 * np.pi * t), np.zeros(samples), z]
    into = np.minimum(np.clip(z, 0, None), np.clip(length - z, 0, None))  # distance into the S part
    radii = bulb + (radius - bulb) * np.clip(into / taper, 0, 1)
    params = {"radius": radius, "bulb": bulb, "amplitude": amplitude, "s_length": length, "ends": ends,
              "taper": taper, "samples": samples}
    return _tube_scene("s_bend", params, curve, radii, wall, sides, ends - 0.3,
                       radius * np.cos(np.pi / sides), "tube inradius: radius x cos(pi / sides)")


# --- Scale diversity and harder roadmaps -------------------------------------------------------
# The families above have passages about 1 across. The builders below make scenes of other
# scales and shapes: `scaled` multiplies any scene, and the new families take their sizes as
# parameters (lengths in scene units, the passage of each stated in its docstring).


def scaled(scene, s):
    """The same scene s times larger: mesh, workspace, start, goal and passage formula scaled about
    the origin; params gain "scale": s (1 for every unscaled scene)."""
    V, F = scene.mesh
    sc = lambda p: tuple(float(x) * s for x in p)
    notes = dict(scene.notes)
    if "expected_radius" in notes:
        notes["expected_radius"] *= s
    if "measure_box" in notes:
        notes["measure_box"] = [sc(notes["measure_box"][0]), sc(notes["measure_box"][1])]
    return Scene(scene.family, dict(scene.params, scale=s), (np.asarray(V, float) * s, F),
                 (sc(scene.workspace[0]), sc(scene.workspace[1])), sc(scene.start), sc(scene.goal), scene.axis,
                 None if scene.formula is None else scene.formula * s, scene.formula_note, notes)


def tunnel_l(side=1.0, block=((0, 0, 0), (5.5, 3, 3.5)), top=(1.5, 4.5), turn=1.5, end=3.5,
             chamber=((3.2, 0.4, 0.4), (5.1, 2.6, 2.6))):
    """An L-shaped tunnel in a solid block: a square channel of width `side` down from the top
    face at x = top[0] to z = turn, then along +x to x = end, into a closed chamber; the robot
    starts above the entrance and ends in the chamber's middle (the only way there is the tunnel).
    Passage radius side / 2. Built at unit scale; `scaled` makes the large versions."""
    y = (block[0][1] + block[1][1]) / 2
    scene = duct("L", block, [(top[0], y, top[1]), (top[0], y, turn), (end, y, turn)], side, chambers=[chamber])
    scene.family = "tunnel_l"
    return scene


def _bulb_radii(curve, radius, bulb, ends, taper):
    """Tube radii along a polyline: `bulb` within arc length `ends` of either end, `radius` from
    ends + taper on, linear between (no bulbs when bulb is None)."""
    if bulb is None:
        return np.full(len(curve), radius)
    s = np.concatenate([[0], np.cumsum(np.linalg.norm(np.diff(curve, axis=0), axis=1))])
    into = np.minimum(s, s[-1] - s)
    return bulb + (radius - bulb) * np.clip((into - ends) / taper, 0, 1)


def elbow(radius=0.6, bend=1.5, legs=(2.0, 2.0), wall=0.3, sides=16, end_offset=1.0, arc_samples=12,
          bulb=None, ends=2.0, taper=0.5):
    """A closed round tube (polygon of `sides`) bent through 90 degrees: a straight leg down along
    -z, a quarter circle of centreline radius `bend`, a straight leg along +x. The robot goes from
    one end to the other. With `bulb`, the tube is that wide within `ends` of both ends (so that a
    robot wider than the tube has room at start and goal), narrowing over `taper`. Passage radius
    radius x cos(pi / sides)."""
    th = np.linspace(0, np.pi / 2, arc_samples)
    arc = np.c_[bend * (1 - np.cos(th)), np.zeros_like(th), -bend * np.sin(th)]
    n = 3 if bulb is None else 9
    down = np.c_[np.zeros(n), np.zeros(n), np.linspace(legs[0], 0, n)][:-1]
    along = np.c_[bend + np.linspace(0, legs[1], n), np.zeros(n), np.full(n, -bend)][1:]
    curve = np.concatenate([down, arc, along])
    params = {"radius": radius, "bend": bend, "legs": list(legs)}
    if bulb is not None:
        params.update(bulb=bulb, ends=ends, taper=taper)
    return _tube_scene("elbow", params, curve, _bulb_radii(curve, radius, bulb, ends, taper), wall, sides, end_offset,
                       radius * np.cos(np.pi / sides), "tube inradius: radius x cos(pi / sides)")


def long_tube(radius=0.4, points=((0, 0, 0), (3, 0.5, 1.5), (5, 3, 3), (7, 4, 6)), samples=48, wall=0.2, sides=12,
              end_offset=0.8, bulb=None, ends=1.0, taper=0.4):
    """A long thin closed tube along a smooth curve through `points` (a Catmull-Rom spline) running
    diagonally across its bounding box, so that most of the workspace box lies outside the tube:
    uniform sampling rarely lands inside. `bulb`, `ends` and `taper` widen both ends as in elbow().
    Passage radius radius x cos(pi / sides)."""
    P = np.asarray(points, float)
    Q = np.concatenate([[2 * P[0] - P[1]], P, [2 * P[-1] - P[-2]]])
    curve = []
    per = samples // (len(P) - 1)
    for i in range(1, len(Q) - 2):
        p0, p1, p2, p3 = Q[i - 1], Q[i], Q[i + 1], Q[i + 2]
        for t in np.linspace(0, 1, per, endpoint=False):
            curve.append(0.5 * (2 * p1 + (-p0 + p2) * t + (2 * p0 - 5 * p1 + 4 * p2 - p3) * t ** 2
                                + (-p0 + 3 * p1 - 3 * p2 + p3) * t ** 3))
    curve = np.array(curve + [P[-1]])
    params = {"radius": radius, "points": [list(p) for p in points], "samples": len(curve)}
    if bulb is not None:
        params.update(bulb=bulb, ends=ends, taper=taper)
    return _tube_scene("long_tube", params, curve, _bulb_radii(curve, radius, bulb, ends, taper), wall, sides, end_offset,
                       radius * np.cos(np.pi / sides), "tube inradius: radius x cos(pi / sides)")


def funnel_trap(throat=1.2, mouth=4.0, depth=8.0, neck=4.0, radius=16.0, height=20.0, wall=1.0, segments=48,
                start=(9.0, 3.0), goal_above=4.0, reverse=False, family="bug_trap_funnel"):
    """A large closed pot whose only opening is a funnel pointing inwards from its lid: a cone from
    a mouth of radius `mouth` in the lid down to a throat of radius `throat`, `depth` below the lid,
    run on by a tube of that radius `neck` long (the wall is `wall` thick). The throat is small
    against the pot, so uniform samples rarely land in it, and the tube hides it from most of the
    pot. The robot starts on the pot's floor at (start[0], 0, wall + start[1]), away from the axis,
    and goes to `goal_above` over the mouth; `reverse` swaps start and goal. Passage radius
    throat x cos(pi / segments)."""
    R, H, w = radius, height, wall
    # Solid on the left of the (r, z) profile, counter-clockwise: floor, outer wall, lid, the
    # funnel's inner face down to the tube's end and its outer face back up, the cavity's roof,
    # wall and floor.
    slope = (mouth - throat) / depth
    z_end = H - depth - neck
    prof = [(0.0, 0.0), (R, 0.0), (R, H), (mouth, H), (throat, H - depth), (throat, z_end), (throat + w, z_end),
            (throat + w, H - depth + w * slope), (mouth + w + slope * w, H - w), (R - w, H - w), (R - w, w), (0.0, w)]
    mesh = meshes.revolve(prof, segments)
    params = {"throat": throat, "mouth": mouth, "depth": depth, "neck": neck, "radius": radius, "height": height,
              "wall": wall, "segments": segments, "start": list(start), "goal_above": goal_above, "reverse": reverse}
    inside = (float(start[0]), 0.0, w + float(start[1]))
    outside = (0.0, 0.0, H + goal_above)
    s, g = (outside, inside) if reverse else (inside, outside)
    ws = ((-R - 0.5, -R - 0.5, -0.5), (R + 0.5, R + 0.5, H + goal_above + 3.0))
    scene = Scene(family, params, mesh, ws, s, g, (0, 0, -1) if reverse else (0, 0, 1),
                  throat * np.cos(np.pi / segments), "throat radius x cos(pi / segments)")
    return scene


def slot_plate(size=(24.0, 24.0), slot=(0.9, 3.0), at=(15.0, 9.0), thickness=0.4, z=3.0, clear=2.5,
               offsets=((-3.0, 3.0), (3.0, 3.0))):
    """A large plate with one narrow slot (slot[0] x slot[1], off centre at `at`): a large workspace
    and a tiny passage. Start and goal are `clear` above and below the plate, shifted from the
    slot's centre by offsets[0] and offsets[1] in (x, y), so that the straight line between them
    hits the plate. Passage radius slot[0] / 2; the passage is measured in a box around the slot,
    start and goal (measure_box)."""
    cx, cy = at
    paint = [((0, 0, z), (size[0], size[1], z + thickness), True),
             ((cx - slot[0] / 2, cy - slot[1] / 2, z - 1), (cx + slot[0] / 2, cy + slot[1] / 2, z + thickness + 1), False)]
    mesh = meshes.painted_solid(paint, bounds=((-1, -1, z - 1), (size[0] + 1, size[1] + 1, z + thickness + 1)))
    ws = ((0, 0, 0), (size[0], size[1], 2 * z + thickness))
    params = {"size": list(size), "slot": list(slot), "at": list(at), "thickness": thickness, "z": z,
              "offsets": [list(o) for o in offsets]}
    (sx, sy), (gx, gy) = offsets
    scene = Scene("slot_plate", params, mesh, ws, (cx + sx, cy + sy, z + thickness + clear), (cx + gx, cy + gy, z - clear),
                  (0, 0, -1), slot[0] / 2, "half the slot width")
    m = max(slot[1] / 2, float(np.max(np.abs(offsets)))) + 2.0
    scene.notes["measure_box"] = [(cx - m, cy - m, 0.0), (cx + m, cy + m, 2 * z + thickness)]
    return scene


def duct_z_wide():
    """The Z duct of duct_z with its channel twice as wide relative to the block."""
    return duct("Z", ((0, 0, 0), (7, 4, 5)), [(1.75, 2, 6), (1.75, 2, 2.5), (5.25, 2, 2.5), (5.25, 2, -1)], 2.0,
                start_lift=1.6, goal_drop=1.6, margin=2.8)
