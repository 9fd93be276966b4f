#!/usr/bin/python3
"""Write a bumpy peanut robot as an OBJ: a closed, outward-oriented, non-convex surface.

The surface is a geodesic sphere (each icosahedron face cut into F x F triangles, 20 F^2 faces)
whose vertices are moved along their direction d to radius

    r(d) = R * (1 + waist * (2 d_z^2 - 1) + bumps * b(d)),

a peanut along z (poles R (1 + waist), waist R (1 - waist)) with smooth low-frequency bumps b.
Every ray from the centre meets the surface once (r > 0 everywhere), so the displaced sphere stays
a manifold without self-intersections. The script checks the result and exits 1 if it is not
closed, not consistently oriented, not outward, not star-shaped about the centre (a face turned
towards it) or not non-convex by the stated margin.
"""

import argparse
import sys

import numpy as np


def icosahedron():
    t = (1.0 + 5.0**0.5) / 2.0
    v = np.array(
        [
            [-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0],
            [0, -1, t], [0, 1, t], [0, -1, -t], [0, 1, -t],
            [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1],
        ],
        dtype=float,
    )
    f = [
        [0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11],
        [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8],
        [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9],
        [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1],
    ]
    return v / np.linalg.norm(v[0]), f


def geodesic_sphere(freq):
    """Unit sphere of 20 freq^2 faces; shared edge vertices are merged by an exact integer key."""
    base, faces = icosahedron()
    index = {}
    verts = []
    out = []

    def vertex(face, i, j):
        # Barycentric lattice point (freq-i-j, i, j) on the face; its key is the same from
        # either face of a shared edge because it is written over the original vertex ids.
        weights = {face[0]: freq - i - j, face[1]: i, face[2]: j}
        key = tuple(sorted((k, w) for k, w in weights.items() if w > 0))
        if key not in index:
            p = sum(base[k] * w for k, w in key) / freq
            index[key] = len(verts)
            verts.append(p / np.linalg.norm(p))
        return index[key]

    for face in faces:
        for i in range(freq):
            for j in range(freq - i):
                a, b, c = vertex(face, i, j), vertex(face, i + 1, j), vertex(face, i, j + 1)
                out.append([a, b, c])
                if i + j < freq - 1:
                    out.append([b, vertex(face, i + 1, j + 1), c])
    return np.array(verts), np.array(out, dtype=np.int64)


def radius(d, args):
    x, y, z = d[:, 0], d[:, 1], d[:, 2]
    # Products of low-order trigonometric terms: smooth, bounded by 1, a few bumps per lobe.
    b = np.sin(3.0 * x + 0.4) * np.cos(2.0 * y - 0.3) * np.cos(1.5 * z + 0.2)
    return args.radius * (1.0 + args.waist * (2.0 * z * z - 1.0) + args.bumps * b)


def signed_volume(v, f):
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def check_closed_oriented(f):
    """Every directed edge once, and its reverse once: closed, manifold, consistently oriented."""
    directed = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    keys = set(map(tuple, directed.tolist()))
    if len(keys) != len(directed):
        return "a directed edge appears twice (non-manifold or inconsistently oriented)"
    for a, b in keys:
        if (b, a) not in keys:
            return f"edge {a}-{b} has no opposite half-edge (open surface)"
    v, e = f.max() + 1, len(directed) // 2
    if v - e + len(f) != 2:
        return f"Euler characteristic {v - e + len(f)}, not 2 (not a sphere)"
    return None


def hull_volume(v):
    from scipy.spatial import ConvexHull

    return float(ConvexHull(v).volume)


def reflex_edges(v, f):
    """Edges whose two faces bend inward: a convex surface has none."""
    first = {}
    count = 0
    for t, face in enumerate(f):
        for k in range(3):
            a, b, other = face[k], face[(k + 1) % 3], face[(k + 2) % 3]
            if (b, a) in first:
                s, _ = first.pop((b, a))
                n = np.cross(v[f[s][1]] - v[f[s][0]], v[f[s][2]] - v[f[s][0]])
                count += (v[other] - v[f[s][0]]) @ n > 1e-12 * np.linalg.norm(n)
            else:
                first[(a, b)] = (t, other)
    return int(count)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--out", default="bumpy_peanut.obj", help="OBJ file to write")
    p.add_argument("--freq", type=int, default=23, help="edge divisions per icosahedron face "
                   "(20 freq^2 faces; 23 gives 10580)")
    p.add_argument("--radius", type=float, default=1.0, help="R, the mean radius [L]")
    p.add_argument("--waist", type=float, default=0.4, help="peanut depth: poles R(1+w), "
                   "waist R(1-w); 0 <= w < 1")
    p.add_argument("--bumps", type=float, default=0.06, help="bump amplitude relative to R")
    p.add_argument("--min-concavity", type=float, default=0.03,
                   help="required (hull volume - volume) / hull volume")
    p.add_argument("--decimals", type=int, default=4, help="decimals written per coordinate")
    args = p.parse_args()
    if args.freq < 1 or not 0.0 <= args.waist < 1.0 or args.bumps < 0.0:
        p.error("need freq >= 1, 0 <= waist < 1, bumps >= 0")
    if args.waist + args.bumps >= 1.0:
        p.error("waist + bumps must be below 1 so the radius stays positive (star-shaped)")

    d, f = geodesic_sphere(args.freq)
    v = d * radius(d, args)[:, None]
    v = np.round(v, args.decimals)

    problem = check_closed_oriented(f)
    vol = signed_volume(v, f)
    if problem is None and vol <= 0.0:
        problem = f"signed volume {vol:.6f} is not positive (faces point inward)"
    # Each face facing away from the centre keeps it inside its own cone of directions, and the
    # cones of a geodesic sphere's faces only share their sides: no two faces can cross.
    tet = np.einsum("ij,ij->i", v[f[:, 0]], np.cross(v[f[:, 1]], v[f[:, 2]]))
    if problem is None and (tet <= 0.0).any():
        problem = f"face {int(np.argmin(tet))} does not face away from the centre (not star-shaped)"
    reflex = reflex_edges(v, f)
    if problem is None and reflex == 0:
        problem = "no reflex edge: the surface is convex"
    try:
        hull = hull_volume(v)
    except ImportError:
        # The reflex edges already prove non-convexity; only the margin needs scipy.
        hull = float("nan")
        print("generate_robot.py: scipy missing, hull margin not checked", file=sys.stderr)
    concavity = (hull - vol) / hull
    if problem is None and concavity < args.min_concavity:
        problem = f"concavity {concavity:.4f} below --min-concavity {args.min_concavity}"

    ext = v.max(axis=0) - v.min(axis=0)
    print(f"{len(v)} vertices, {len(f)} faces; volume {vol:.5f}, convex hull {hull:.5f}, "
          f"concavity {concavity:.4f}, {reflex} reflex edges; extent {ext[0]:.4f} x {ext[1]:.4f} x {ext[2]:.4f}; "
          f"narrowest width at the waist (|z| < 0.02 R) "
          f"{2 * np.hypot(v[:, 0], v[:, 1])[np.abs(v[:, 2]) < 0.02 * args.radius].min():.4f}")
    if problem is not None:
        print(f"generate_robot.py: {problem}", file=sys.stderr)
        return 1
    with open(args.out, "w") as out:
        out.write(f"# bumpy peanut: generate_robot.py --freq {args.freq} --radius {args.radius} "
                  f"--waist {args.waist} --bumps {args.bumps} --decimals {args.decimals}\n")
        fmt = f"v %.{args.decimals}f %.{args.decimals}f %.{args.decimals}f\n"
        out.writelines(fmt % tuple(p) for p in v)
        out.writelines(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
