"""Robot shapes of the benchmark, sized by the width that has to pass an opening.

Kinds: ball (icosphere, 2 subdivisions; ball_s1 and ball_s3 with 1 and 3), capsule (round-ended
cylinder 3.3 radii long; capsule_l4 and capsule_l6 4 and 6 radii long, i.e. a cylindrical part of
2 and 4 radii), ellipsoid, peanut.

width: ball and capsule, the diameter; ellipsoid (semi-axes 1.5 b, b, 0.75 b), the middle axis
x 2 = 2 b (the smallest round hole it passes rigidly, broadside on); peanut (two overlapping
balls of radius rho, smoothly joined), its widest cross-section across the long axis, 2 rho.
Elongated robots are laid along `axis`. The ellipsoid and the peanut are mesh files: geodesic
spheres (500 triangles) mapped onto the shape, written centred on the origin (the loader centres
the rest shape on robot.start).
"""
import os

import numpy as np

import meshes

KINDS = ("ball", "ball_s1", "ball_s3", "capsule", "capsule_l4", "capsule_l6", "ellipsoid", "peanut")
# Icosphere subdivisions of the ball kinds (20 * 4^s triangles) and overall length over radius of
# the capsule kinds: capsule_l4 and capsule_l6 have a cylindrical part 2 and 4 radii long.
BALL_SUBDIVISIONS = {"ball": 2, "ball_s1": 1, "ball_s3": 3}
CAPSULE_LENGTHS = {"capsule": 3.3, "capsule_l4": 4.0, "capsule_l6": 6.0}
ELLIPSOID_AXES = (1.5, 1.0, 0.75)
PEANUT_OFFSET = 0.7   # lobe centres at +-0.7 rho
PEANUT_BLEND = 0.3    # smooth-minimum radius (x rho) filling the waist
CAPSULE_LENGTH = 3.3  # overall length over radius, as the paper's capsules (2.0 / 0.6)
FREQUENCY = 5         # geodesic sphere: 20 * 5^2 = 500 triangles


def ellipsoid_mesh(b, axis):
    V, F = meshes.geodesic_sphere(FREQUENCY)
    V = V * (b * np.array(ELLIPSOID_AXES))
    return V @ meshes.rotation_from_x(axis).T, F


def _peanut_sdf(P, rho):
    """Smooth union of two balls of radius rho centred at +-PEANUT_OFFSET rho on x."""
    c = np.array([PEANUT_OFFSET * rho, 0, 0])
    a = np.linalg.norm(P - c, axis=-1) - rho
    b = np.linalg.norm(P + c, axis=-1) - rho
    k = PEANUT_BLEND * rho
    h = np.clip(k - np.abs(a - b), 0, None) / k
    return np.minimum(a, b) - h * h * k / 4


def peanut_mesh(rho, axis):
    """Each geodesic-sphere direction pushed out to the surface (the shape is star-shaped about its
    centre), by bisection on the distance along the ray."""
    U, F = meshes.geodesic_sphere(FREQUENCY)
    lo, hi = np.zeros(len(U)), np.full(len(U), (1 + PEANUT_OFFSET) * rho * 1.5)
    for _ in range(50):
        mid = (lo + hi) / 2
        outside = _peanut_sdf(U * mid[:, None], rho) > 0
        hi, lo = np.where(outside, mid, hi), np.where(outside, lo, mid)
    V = U * ((lo + hi) / 2)[:, None]
    return V @ meshes.rotation_from_x(axis).T, F


def robot(kind, width, axis, mesh_dir, stem):
    """(robot.shape config dict, info) for a robot of this kind and width; mesh robots are written
    to mesh_dir/stem.obj and named by that path in the dict."""
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    r = width / 2
    if kind in BALL_SUBDIVISIONS:
        s = BALL_SUBDIVISIONS[kind]
        return {"icosphere": {"radius": _r(r), "subdivisions": s}}, {"half_length": r, "triangles": 20 * 4 ** s,
                                                                     "R": characteristic_radius(kind, width)}
    if kind in CAPSULE_LENGTHS:
        length = CAPSULE_LENGTHS[kind] * r
        rings = 15 if kind == "capsule" else int(round(15 * CAPSULE_LENGTHS[kind] / CAPSULE_LENGTH))
        shape = {"cylinder": {"radius": _r(r), "length": _r(length), "segments": 24, "rings": rings,
                              "axis": [_r(x) for x in axis], "round_ends": True}}
        return shape, {"half_length": length / 2, "triangles": 2 * 24 * (rings - 1),
                       "R": characteristic_radius(kind, width)}
    if kind == "ellipsoid":
        mesh, half = ellipsoid_mesh(r, axis), ELLIPSOID_AXES[0] * r
    elif kind == "peanut":
        mesh = peanut_mesh(r, axis)
        half = float(np.max(np.linalg.norm(mesh[0], axis=1)))
    else:
        raise ValueError(f"unknown robot kind {kind!r}")
    path = os.path.join(mesh_dir, f"{stem}.obj")
    meshes.write_obj(path, mesh, f"benchmark robot: {kind}, width {width:.4f}, long axis {np.round(axis, 4).tolist()}\n"
                                 "written by experiments/benchmark/generate.py")
    return {"mesh": path}, {"half_length": half, "triangles": len(mesh[1]), "measured_width": measured_width(mesh, axis),
                            "R": characteristic_radius(kind, width, mesh)}


def characteristic_radius(kind, width, mesh=None):
    """softpath's R, the radius of the ball of the robot's rest volume, (3 V / 4 pi)^(1/3): from the
    mesh for mesh robots, from the icosphere the loader builds for balls, and from the round-ended
    cylinder's exact shape for capsules (its mesh is a little smaller)."""
    r = width / 2
    if kind in BALL_SUBDIVISIONS:
        volume = meshes.signed_volume(meshes.icosphere(BALL_SUBDIVISIONS[kind], r))
    elif kind in CAPSULE_LENGTHS:
        volume = np.pi * r ** 2 * (CAPSULE_LENGTHS[kind] - 2) * r + 4 / 3 * np.pi * r ** 3
    else:
        volume = meshes.signed_volume(mesh)
    return float((3 * volume / (4 * np.pi)) ** (1 / 3))


def measured_width(mesh, axis):
    """Twice the largest distance of a vertex from the long axis (through the centroid): the widest
    cross-section across it. For the ellipsoid that is 2 b, for the peanut 2 rho."""
    V = mesh[0] - mesh[0].mean(axis=0)
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    radial = V - np.outer(V @ a, a)
    return float(2 * np.max(np.linalg.norm(radial, axis=1)))


def _r(x):
    return round(float(x), 4)
