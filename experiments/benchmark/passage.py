"""The narrowest passage of a scene: the radius of the largest ball that can travel from start to
goal inside the workspace box.

On a regular grid of the workspace, every point gets its clearance: the exact distance to the
nearest obstacle triangle (point-triangle distance, vectorised, each triangle only against the
grid points within `cap` of its bounding box; farther points keep `cap`), and 0 inside an
obstacle (a vertical ray's signed crossings: a winding number, so overlapping closed parts count
as inside). The bottleneck is then the largest clearance c such that the grid points of
clearance >= c connect start and goal (6-neighbour components, a binary search over the sorted
clearance values). Its error against the continuous bottleneck is within the grid step h.
"""
import numpy as np
from scipy import ndimage


def point_triangle_distance(px, py, pz, a, b, c):
    """Exact distance from the points (broadcast arrays px, py, pz) to triangle abc."""
    P = [px - a[0], py - a[1], pz - a[2]]
    ab, ac = b - a, c - a
    n = np.cross(ab, ac)
    n = n / np.linalg.norm(n)
    # Barycentric coordinates of the projection on the plane.
    d00, d01, d11 = ab @ ab, ab @ ac, ac @ ac
    d20 = P[0] * ab[0] + P[1] * ab[1] + P[2] * ab[2]
    d21 = P[0] * ac[0] + P[1] * ac[1] + P[2] * ac[2]
    den = d00 * d11 - d01 * d01
    v = (d11 * d20 - d01 * d21) / den
    w = (d00 * d21 - d01 * d20) / den
    plane = np.abs(P[0] * n[0] + P[1] * n[1] + P[2] * n[2])
    inside = (v >= 0) & (w >= 0) & (v + w <= 1)
    edges = np.minimum(np.minimum(_segment_distance(P, np.zeros(3), ab), _segment_distance(P, ab, ac)),
                       _segment_distance(P, ac, np.zeros(3)))
    return np.where(inside, plane, edges)


def _segment_distance(P, s0, s1):
    d = s1 - s0
    q = [P[k] - s0[k] for k in range(3)]
    t = np.clip((q[0] * d[0] + q[1] * d[1] + q[2] * d[2]) / (d @ d), 0.0, 1.0)
    return np.sqrt(sum((q[k] - t * d[k]) ** 2 for k in range(3)))


class Grid:
    """Points lo + i h of the workspace box (its faces included), along each axis."""

    def __init__(self, lo, hi, h):
        self.h = h
        self.lo = np.asarray(lo, float)
        n = np.maximum(np.round((np.asarray(hi, float) - self.lo) / h).astype(int), 1) + 1
        self.axes = [self.lo[k] + np.arange(n[k]) * h for k in range(3)]
        self.shape = tuple(n)

    def index(self, p):
        return tuple(int(np.clip(np.round((p[k] - self.lo[k]) / self.h), 0, self.shape[k] - 1)) for k in range(3))

    def window(self, lo, hi):
        """Index slices of the grid points within [lo, hi]."""
        return tuple(slice(int(np.searchsorted(ax, lo[k])), int(np.searchsorted(ax, hi[k], side="right")))
                     for k, ax in enumerate(self.axes))


def distance_field(grid, mesh, cap):
    V, F = np.asarray(mesh[0], np.float32), mesh[1]  # float32: twice as fast, ample for distances
    axes = [ax.astype(np.float32) for ax in grid.axes]
    D = np.full(grid.shape, cap, np.float32)
    for tri in F:
        a, b, c = V[tri]
        if np.linalg.norm(np.cross(b - a, c - a)) < 1e-14:
            continue
        w = grid.window(np.minimum(np.minimum(a, b), c) - cap, np.maximum(np.maximum(a, b), c) + cap)
        if any(s.start >= s.stop for s in w):
            continue
        px, py, pz = (axes[k][w[k]].reshape([-1 if j == k else 1 for j in range(3)]) for k in range(3))
        D[w] = np.minimum(D[w], point_triangle_distance(px, py, pz, a, b, c))
    return D.astype(float)


def inside_mask(grid, mesh):
    """Winding number of every grid point from the signed crossings of the ray towards +z."""
    V, F = mesh
    # Columns are shifted by a tiny irrational amount so no ray runs exactly along an edge.
    xs, ys = grid.axes[0] + 1.1e-7 * np.pi, grid.axes[1] + 1.3e-7 * np.e
    zs = grid.axes[2]
    acc = np.zeros((grid.shape[0], grid.shape[1], grid.shape[2] + 1))
    for tri in F:
        a, b, c = V[tri]
        nz = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
        if abs(nz) < 1e-14:
            continue
        i0, i1 = np.searchsorted(xs, min(a[0], b[0], c[0])), np.searchsorted(xs, max(a[0], b[0], c[0]))
        j0, j1 = np.searchsorted(ys, min(a[1], b[1], c[1])), np.searchsorted(ys, max(a[1], b[1], c[1]))
        if i0 >= i1 or j0 >= j1:
            continue
        X, Y = np.meshgrid(xs[i0:i1], ys[j0:j1], indexing="ij")
        u = ((b[0] - X) * (c[1] - Y) - (b[1] - Y) * (c[0] - X)) / nz
        v = ((c[0] - X) * (a[1] - Y) - (c[1] - Y) * (a[0] - X)) / nz
        hit = (u >= 0) & (v >= 0) & (u + v <= 1)
        if not hit.any():
            continue
        z = u * a[2] + v * b[2] + (1 - u - v) * c[2]
        ii, jj = np.nonzero(hit)
        k = np.searchsorted(zs, z[hit])  # grid points below the crossing: 0..k-1
        s = np.sign(nz)
        np.add.at(acc, (ii + i0, jj + j0, np.zeros_like(k)), s)
        np.add.at(acc, (ii + i0, jj + j0, k), -s)
    winding = np.cumsum(acc, axis=2)[:, :, :-1]
    return np.abs(winding) > 0.5


def clearance_field(grid, mesh, cap):
    D = distance_field(grid, mesh, cap)
    D[inside_mask(grid, mesh)] = 0.0
    return D


def bottleneck(clearance, start, goal):
    """Largest c such that the cells of clearance >= c join the start and goal cells (6-connected);
    0 when even clearance > 0 does not join them."""
    cap = min(clearance[start], clearance[goal])
    values = np.unique(clearance[(clearance > 0) & (clearance <= cap)])
    connected = lambda c: _joined(clearance >= c, start, goal)
    if len(values) == 0 or not connected(values[0]):
        return 0.0
    lo, hi = 0, len(values) - 1  # connected(values[lo]) holds
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if connected(values[mid]):
            lo = mid
        else:
            hi = mid - 1
    return float(values[lo])


def _joined(mask, start, goal):
    labels, _ = ndimage.label(mask)
    return labels[start] != 0 and labels[start] == labels[goal]


def narrowest_passage(mesh, workspace, start, goal, h, cap):
    """(radius, clearance at start, clearance at goal) on a grid of step h over the workspace.
    Clearances above `cap` are not resolved: a result equal to cap means 'at least cap'."""
    grid = Grid(workspace[0], workspace[1], h)
    C = clearance_field(grid, mesh, cap)
    s, g = grid.index(start), grid.index(goal)
    return bottleneck(C, s, g), float(C[s]), float(C[g])


def exact_clearance(mesh, point):
    """Exact distance from one point to the mesh."""
    V, F = mesh
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    p = np.asarray(point, float)
    return float(min(point_triangle_distance(np.array(p[0]), np.array(p[1]), np.array(p[2]), a[i], b[i], c[i])
                     for i in range(len(F))))
