"""Closed, outward-oriented triangle meshes for the benchmark scenes and robots.

A mesh is a pair (V, F): V an (n, 3) float array, F an (m, 3) int array of counter-clockwise
(outward) triangles. Builders here make every mesh closed by construction; `closure_defects`
checks it (every directed edge is matched by its reverse as often as it occurs).
"""
import numpy as np


def merge(meshes):
    """One mesh holding several closed components (no vertex belongs to two of them)."""
    vs, fs, offset = [], [], 0
    for V, F in meshes:
        vs.append(np.asarray(V, float))
        fs.append(np.asarray(F, int) + offset)
        offset += len(V)
    return np.concatenate(vs), np.concatenate(fs)


def flipped(mesh):
    V, F = mesh
    return V, F[:, ::-1].copy()


def box(lo, hi):
    """Axis-aligned box, 12 outward triangles."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    V = np.array([[(hi if (i >> k) & 1 else lo)[k] for k in range(3)] for i in range(8)])
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    return V, quads_to_tris(quads)


def quads_to_tris(quads):
    q = np.asarray(quads, int).reshape(-1, 4)
    return np.concatenate([q[:, [0, 1, 2]], q[:, [0, 2, 3]]])


def painted_solid(paint, bounds=None):
    """Surface of a union of grid cells. `paint` is a list of (lo, hi, solid) boxes applied in
    order to the cells of the rectilinear grid through every box corner: later boxes overwrite
    earlier ones, so a block with channels is [(block, True), (channel, False), ...]. The boundary
    faces between solid and empty cells become outward quads."""
    axes = [np.unique(np.concatenate([[b[0][k], b[1][k]] for b in paint])) for k in range(3)]
    if bounds is not None:
        axes = [a[(a >= bounds[0][k] - 1e-12) & (a <= bounds[1][k] + 1e-12)] for k, a in enumerate(axes)]
    centres = [(a[:-1] + a[1:]) / 2 for a in axes]
    solid = np.zeros([len(c) for c in centres], bool)
    for lo, hi, value in paint:
        sel = [(c > lo[k]) & (c < hi[k]) for k, c in enumerate(centres)]
        solid[np.ix_(*sel)] = value
    return grid_surface(axes, solid)


def grid_surface(axes, solid):
    shape = [len(a) for a in axes]
    vid = lambda i, j, k: (i * shape[1] + j) * shape[2] + k
    quads = []
    padded = np.pad(solid, 1)
    for axis in range(3):
        lo = np.take(padded, range(0, padded.shape[axis] - 1), axis=axis)
        hi = np.take(padded, range(1, padded.shape[axis]), axis=axis)
        other = [a for a in range(3) if a != axis]
        lo, hi = _inner(lo, other), _inner(hi, other)
        for idx in np.argwhere(lo != hi):
            quads.append(_face_quad(axis, idx, bool(lo[tuple(idx)]), vid))
    F = quads_to_tris(quads)
    used, F = np.unique(F, return_inverse=True)
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    return grid[used], F.reshape(-1, 3)


def _inner(x, other):
    for o in other:
        x = np.take(x, range(1, x.shape[o] - 1), axis=o)
    return x


def _face_quad(axis, idx, solid_below, vid):
    """The quad on grid plane idx[axis] spanning cell idx in the two other axes, facing +axis when
    the solid is below it (cell idx[axis]-1 of the unpadded grid), else -axis."""
    u, v = (axis + 1) % 3, (axis + 2) % 3
    corners = []
    for du, dv in ((0, 0), (1, 0), (1, 1), (0, 1)):
        p = list(idx)
        p[u] += du
        p[v] += dv
        corners.append(vid(*p))
    return corners if solid_below else corners[::-1]


def revolve(profile, segments, centre=(0.0, 0.0, 0.0)):
    """Solid of revolution about +z of a closed (r, z) polygon, counter-clockwise with the solid on
    its left. Points with r == 0 lie on the axis: their edges become fans and edges along the axis
    vanish, so a profile touching the axis several times gives several closed components."""
    th = 2 * np.pi * np.arange(segments) / segments
    verts, ids = [], []
    for r, z in profile:
        if r == 0:
            ids.append([len(verts)] * segments)
            verts.append((0.0, 0.0, z))
        else:
            ids.append(list(range(len(verts), len(verts) + segments)))
            verts.extend((r * np.cos(t), r * np.sin(t), z) for t in th)
    tris = []
    n = len(profile)
    for i in range(n):
        a, b = ids[i], ids[(i + 1) % n]
        if profile[i][0] == 0 and profile[(i + 1) % n][0] == 0:
            continue
        for j in range(segments):
            k = (j + 1) % segments
            tris += [(a[j], a[k], b[k]), (a[j], b[k], b[j])]
    F = np.array([t for t in tris if len(set(t)) == 3])
    return np.array(verts) + np.asarray(centre, float), F


def transport_frames(points):
    """Rotation-minimising frames (tangent, normal, binormal) along a polyline."""
    P = np.asarray(points, float)
    T = np.gradient(P, axis=0)
    T /= np.linalg.norm(T, axis=1, keepdims=True)
    seed = np.eye(3)[np.argmin(np.abs(T[0]))]
    N = [np.cross(T[0], seed) / np.linalg.norm(np.cross(T[0], seed))]
    for t in T[1:]:
        n = N[-1] - np.dot(N[-1], t) * t
        N.append(n / np.linalg.norm(n))
    N = np.array(N)
    return T, N, np.cross(T, N)


def swept_tube(points, radii, sides, phase=0.5):
    """Closed tube around a polyline: a regular `sides`-gon of circumradius radii[i] at point i in
    the plane normal to the curve (corners at angles (j + phase) 2 pi / sides), end caps fanned
    from the end points."""
    P = np.asarray(points, float)
    T, N, B = transport_frames(P)
    ang = 2 * np.pi * (np.arange(sides) + phase) / sides
    rings = P[:, None, :] + np.asarray(radii, float)[:, None, None] * (
        np.cos(ang)[None, :, None] * N[:, None, :] + np.sin(ang)[None, :, None] * B[:, None, :])
    m = len(P)
    V = np.concatenate([rings.reshape(-1, 3), P[[0, -1]]])
    ring = lambda i, j: i * sides + (j % sides)
    quads = [(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), ring(i, j + 1)) for i in range(m - 1) for j in range(sides)]
    first, last = m * sides, m * sides + 1
    caps = [(first, ring(0, j), ring(0, j + 1)) for j in range(sides)]
    caps += [(last, ring(m - 1, j + 1), ring(m - 1, j)) for j in range(sides)]
    F = np.concatenate([quads_to_tris(quads), np.array(caps)])
    return orient_outward((V, F))


def tube_wall(points, radii, wall, sides):
    """The open-ended wall of a tube (one closed component, a torus): the inner surface along the
    polyline at radii[i], the outer one at radii[i] + wall, joined by annuli at both ends."""
    P = np.asarray(points, float)
    T, N, B = transport_frames(P)
    ang = 2 * np.pi * (np.arange(sides) + 0.5) / sides
    offsets = np.cos(ang)[None, :, None] * N[:, None, :] + np.sin(ang)[None, :, None] * B[:, None, :]
    r = np.asarray(radii, float)[:, None, None]
    m = len(P)
    V = np.concatenate([(P[:, None, :] + r * offsets).reshape(-1, 3), (P[:, None, :] + (r + wall) * offsets).reshape(-1, 3)])
    inner = lambda i, j: i * sides + (j % sides)
    outer = lambda i, j: m * sides + i * sides + (j % sides)
    quads = []
    for j in range(sides):
        for i in range(m - 1):
            quads.append((outer(i, j), outer(i + 1, j), outer(i + 1, j + 1), outer(i, j + 1)))
            quads.append((inner(i, j), inner(i, j + 1), inner(i + 1, j + 1), inner(i + 1, j)))
        quads.append((inner(0, j), outer(0, j), outer(0, j + 1), inner(0, j + 1)))
        quads.append((inner(m - 1, j), inner(m - 1, j + 1), outer(m - 1, j + 1), outer(m - 1, j)))
    return orient_outward((V, quads_to_tris(quads)))


def closed_tube(points, radii, wall, sides):
    """A tube closed at both ends, as three closed outward parts: the open wall (tube_wall, run on
    by half a wall past both ends) and a plug of thickness `wall` beyond each end, so that its
    cavity is enclosed by their union. The parts overlap and share no vertex (the plugs' corners
    are turned by half a side), so a loader that welds equal vertices keeps them apart."""
    P = np.asarray(points, float)
    r = np.asarray(radii, float)
    t0, t1 = _unit(P[0] - P[1]), _unit(P[-1] - P[-2])
    ext = np.concatenate([[P[0] + 0.5 * wall * t0], P, [P[-1] + 0.5 * wall * t1]])
    parts = [tube_wall(ext, np.concatenate([[r[0]], r, [r[-1]]]), wall, sides)]
    for end, out, radius in ((P[0], t0, r[0]), (P[-1], t1, r[-1])):
        parts.append(swept_tube([end, end + wall * out], [radius + wall] * 2, sides, phase=0.0))
    return merge(parts)


def _unit(v):
    return v / np.linalg.norm(v)


def geodesic_sphere(frequency):
    """Unit sphere from an icosahedron whose faces are split into frequency^2 triangles."""
    g = (1 + 5 ** 0.5) / 2
    ico = np.array([[-1, g, 0], [1, g, 0], [-1, -g, 0], [1, -g, 0], [0, -1, g], [0, 1, g], [0, -1, -g], [0, 1, -g],
                    [g, 0, -1], [g, 0, 1], [-g, 0, -1], [-g, 0, 1]], float)
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2), (10, 7, 6),
             (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10),
             (8, 6, 7), (9, 8, 1)]
    index, verts, tris = {}, [], []

    def vertex(p):
        p = p / np.linalg.norm(p)
        key = tuple(np.round(p, 9))
        if key not in index:
            index[key] = len(verts)
            verts.append(p)
        return index[key]

    n = frequency
    for a, b, c in faces:
        A, B, C = ico[a], ico[b], ico[c]
        grid = {(i, j): vertex(A + (B - A) * i / n + (C - A) * j / n) for i in range(n + 1) for j in range(n + 1 - i)}
        for i in range(n):
            for j in range(n - i):
                tris.append((grid[i, j], grid[i + 1, j], grid[i, j + 1]))
                if i + j < n - 1:
                    tris.append((grid[i + 1, j], grid[i + 1, j + 1], grid[i, j + 1]))
    return orient_outward((np.array(verts), np.array(tris)))


def icosphere(subdivisions, radius=1.0, centre=(0.0, 0.0, 0.0)):
    V, F = geodesic_sphere(2 ** subdivisions)
    return V * radius + np.asarray(centre, float), F


def signed_volume(mesh):
    V, F = mesh
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6)


def orient_outward(mesh):
    """The mesh with its faces reversed if its volume is negative (one closed component)."""
    return mesh if signed_volume(mesh) > 0 else flipped(mesh)


def closure_defects(mesh):
    """Directed edges not matched by their reverse (0 for a closed, consistently oriented
    mesh), and the number of degenerate (repeated-vertex or zero-area) triangles."""
    V, F = mesh
    e = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    fwd, fc = np.unique(e, axis=0, return_counts=True)
    rev = {tuple(x): c for x, c in zip(*np.unique(e[:, ::-1], axis=0, return_counts=True))}
    unmatched = sum(abs(c - rev.get(tuple(x), 0)) for x, c in zip(fwd, fc))
    area = np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]), axis=1)
    return int(unmatched), int(np.sum(area < 1e-12))


def rotation_from_x(axis):
    """Rotation matrix taking +x to the unit vector of `axis` (the shortest one)."""
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    x = np.array([1.0, 0.0, 0.0])
    v, c = np.cross(x, a), float(np.dot(x, a))
    if np.linalg.norm(v) < 1e-12:
        return np.eye(3) if c > 0 else np.diag([-1.0, -1.0, 1.0])
    K = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + K + K @ K / (1 + c)


def write_obj(path, mesh, comment=""):
    V, F = mesh
    lines = [f"# {line}" for line in comment.splitlines()]
    lines += [f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z in V]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in F]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def read_obj(path):
    """Vertices and triangles of an OBJ file (polygons fanned; 'v/vt/vn' indices accepted)."""
    V, F = [], []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if not parts:
                continue
            if parts[0] == "v":
                V.append([float(x) for x in parts[1:4]])
            elif parts[0] == "f":
                idx = [int(p.split("/")[0]) for p in parts[1:]]
                idx = [i - 1 if i > 0 else len(V) + i for i in idx]
                F += [(idx[0], idx[k], idx[k + 1]) for k in range(1, len(idx) - 1)]
    return np.array(V, float).reshape(-1, 3), np.array(F, int).reshape(-1, 3)
