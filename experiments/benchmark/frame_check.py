"""Independent check of a run's frames: no robot node inside an obstacle deeper than a tolerance.

Reads the run's scene.obj and every frames/*.obj and shares no code with the simulator (nor with
the scene generator): a node is inside when the generalised winding number of the obstacle mesh
at it (the sum of the solid angles of the triangles, over 4 pi) is at least 1/2; its depth is
then its exact distance to the nearest obstacle triangle. Each connected part of the scene is
only asked about the nodes within its bounding box: outside a closed part its winding is 0.
"""
import glob
import os

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

CHUNK = 2_000_000  # node-triangle pairs per vectorised block


def read_obj(path):
    V, F = [], []
    with open(path) as f:
        for line in f:
            if line.startswith("v "):
                V.append(line.split()[1:4])
            elif line.startswith("f "):
                idx = [int(p.split("/")[0]) - 1 for p in line.split()[1:]]
                F += [(idx[0], idx[k], idx[k + 1]) for k in range(1, len(idx) - 1)]
    return np.array(V, float).reshape(-1, 3), np.array(F, int).reshape(-1, 3)


def winding_numbers(P, tris):
    """Generalised winding number at each point of P (n, 3) of the triangles tris (m, 3, 3)
    (Van Oosterom and Strackee's solid angle)."""
    out = np.zeros(len(P))
    step = max(1, CHUNK // max(len(tris), 1))
    for s in range(0, len(P), step):
        p = P[s:s + step, None, :]
        a, b, c = tris[None, :, 0] - p, tris[None, :, 1] - p, tris[None, :, 2] - p
        la, lb, lc = (np.linalg.norm(x, axis=2) for x in (a, b, c))
        num = np.einsum("ijk,ijk->ij", a, np.cross(b, c))
        den = la * lb * lc + np.einsum("ijk,ijk->ij", a, b) * lc + np.einsum("ijk,ijk->ij", b, c) * la \
            + np.einsum("ijk,ijk->ij", c, a) * lb
        out[s:s + step] = 2 * np.arctan2(num, den).sum(axis=1) / (4 * np.pi)
    return out


def distances(P, tris):
    """Exact distance of each point to the nearest triangle (closest point by regions, Ericson,
    Real-Time Collision Detection 5.1.5), vectorised over points x triangles."""
    best = np.full(len(P), np.inf)
    step = max(1, CHUNK // max(len(tris), 1))
    for s in range(0, len(P), step):
        p = P[s:s + step, None, :]
        d = _triangle_distance(p, tris[None, :, 0], tris[None, :, 1], tris[None, :, 2])
        best[s:s + step] = d.min(axis=1)
    return best


def _dot(x, y):
    return np.einsum("...k,...k->...", x, y)


def _triangle_distance(p, a, b, c):
    ab, ac, ap = b - a, c - a, p - a
    d1, d2 = _dot(ab, ap), _dot(ac, ap)
    bp, cp = p - b, p - c
    d3, d4, d5, d6 = _dot(ab, bp), _dot(ac, bp), _dot(ab, cp), _dot(ac, cp)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    with np.errstate(divide="ignore", invalid="ignore"):
        denom = 1.0 / (va + vb + vc)
        v, w = vb * denom, vc * denom
        cases = [  # (condition, v, w) for the closest point a + v ab + w ac, first match wins
            (d1 <= 0) & (d2 <= 0), 0 * d1, 0 * d1,
            (d3 >= 0) & (d4 <= d3), 1 + 0 * d1, 0 * d1,
            (vc <= 0) & (d1 >= 0) & (d3 <= 0), d1 / (d1 - d3), 0 * d1,
            (d6 >= 0) & (d5 <= d6), 0 * d1, 1 + 0 * d1,
            (vb <= 0) & (d2 >= 0) & (d6 <= 0), 0 * d1, d2 / (d2 - d6),
            (va <= 0) & ((d4 - d3) >= 0) & ((d5 - d6) >= 0), 1 - (d4 - d3) / ((d4 - d3) + (d5 - d6)),
            (d4 - d3) / ((d4 - d3) + (d5 - d6)),
        ]
    V, W = v, w
    for k in range(len(cases) - 3, -1, -3):  # apply in reverse so the first case has the last word
        cond, cv, cw = cases[k], cases[k + 1], cases[k + 2]
        V, W = np.where(cond, cv, V), np.where(cond, cw, W)
    q = a + V[..., None] * ab + W[..., None] * ac
    return np.linalg.norm(p - q, axis=-1)


class Obstacles:
    """The scene's triangles split into connected parts, each with its bounding box."""

    def __init__(self, mesh):
        V, F = mesh
        self.tris = V[F]
        n = len(V)
        adj = coo_matrix((np.ones(2 * len(F)), (np.r_[F[:, 0], F[:, 1]], np.r_[F[:, 1], F[:, 2]])), shape=(n, n))
        _, label = connected_components(adj, directed=False)
        part = label[F[:, 0]]
        self.parts = []
        for k in np.unique(part):
            t = self.tris[part == k]
            self.parts.append((t, t.reshape(-1, 3).min(axis=0), t.reshape(-1, 3).max(axis=0)))

    def depth(self, P):
        """Penetration depth of each point: 0 outside, else the distance to the nearest triangle."""
        w = np.zeros(len(P))
        for tris, lo, hi in self.parts:
            near = np.all((P >= lo) & (P <= hi), axis=1)
            if near.any():
                w[near] += winding_numbers(P[near], tris)
        depth = np.zeros(len(P))
        inside = w >= 0.5
        if inside.any():
            depth[inside] = distances(P[inside], self.tris)
        return depth


def check_run(out_dir, tolerance):
    """Summary of every frame of a run: frames read, deepest node and its frame, nodes deeper than
    the tolerance, and whether the run is clean (none)."""
    obstacles = Obstacles(read_obj(os.path.join(out_dir, "scene.obj")))
    frames = sorted(glob.glob(os.path.join(out_dir, "frames", "*.obj")))
    worst, worst_frame, over = 0.0, None, 0
    for path in frames:
        d = obstacles.depth(read_obj(path)[0])
        over += int(np.sum(d > tolerance))
        if d.max(initial=0.0) > worst:
            worst, worst_frame = float(d.max()), os.path.basename(path)
    return {"frames": len(frames), "max_depth": worst, "worst_frame": worst_frame, "nodes_over": over,
            "tolerance": tolerance, "clean": over == 0 and len(frames) > 0}
