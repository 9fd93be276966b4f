"""Scenes the benchmark takes from elsewhere: the paper's four configs (experiments/*.yaml) and the
Parasol Lab environments (experiments/envs/, BSD-3-Clause, see experiments/envs/README.md).

Built-in obstacles are rebuilt here the way geometry/Primitives.cpp builds them (the cup's
profile, icospheres, boxes), so their narrowest passage can be measured like any scene.
"""
import os

import numpy as np
import yaml

import meshes
from families import Scene

EXPERIMENTS = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ENVS = os.path.join(EXPERIMENTS, "envs")


def parasol(file, workspace, start, goal):
    """A Parasol environment with its benchmark query; the robot first moves towards the goal."""
    path = os.path.join(ENVS, file)
    axis = np.subtract(goal, start) / np.linalg.norm(np.subtract(goal, start))
    scene = Scene("parasol", {"file": file}, meshes.read_obj(path), workspace, start, goal, tuple(axis))
    scene.notes["mesh_file"] = path
    return scene


def cup_mesh(c):
    R, rr, rc = c.get("outer_radius", 1.45), c.get("rim_radius", 0.9), c.get("cavity_radius", 1.3)
    H, w = c.get("height", 2.6), c.get("wall", 0.15)
    profile = [(0.0, 0.0), (R, 0.0), (R, H), (rr, H), (rr, H - w * 4 / 3), (rc, H - w * 7 / 3), (rc, w), (0.0, w)]
    return meshes.revolve(profile, c.get("segments", 42), c.get("base_center", (0, 0, 0)))


def euler_xyz(deg):
    """R = Rz Ry Rx of XYZ Euler angles in degrees."""
    x, y, z = np.radians(deg)
    Rx = np.array([[1, 0, 0], [0, np.cos(x), -np.sin(x)], [0, np.sin(x), np.cos(x)]])
    Ry = np.array([[np.cos(y), 0, np.sin(y)], [0, 1, 0], [-np.sin(y), 0, np.cos(y)]])
    Rz = np.array([[np.cos(z), -np.sin(z), 0], [np.sin(z), np.cos(z), 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def obstacle_mesh(item, folder):
    """(mesh, file or None) of one `obstacles:` item of a config."""
    if "mesh" in item:
        path = os.path.normpath(os.path.join(folder, item["mesh"]))
        V, F = meshes.read_obj(path)
        V = V * item.get("scale", 1.0) @ euler_xyz(item.get("rotate_deg", (0, 0, 0))).T + np.asarray(item.get("translate", (0, 0, 0)))
        return (V, F), path
    if "sphere" in item:
        s = item["sphere"]
        return meshes.icosphere(s.get("subdivisions", 3), s.get("radius", 1.0), s.get("center", (0, 0, 0))), None
    if "box" in item:
        return meshes.box(item["box"].get("min", (0, 0, 0)), item["box"].get("max", (1, 1, 1))), None
    return cup_mesh(item["cup"]), None


def robot_record(robot_cfg):
    shape = robot_cfg.get("shape", {"icosphere": {"radius": 1.0}})
    if "icosphere" in shape:
        r, s = shape["icosphere"].get("radius", 1.0), shape["icosphere"].get("subdivisions", 2)
        R = (3 * meshes.signed_volume(meshes.icosphere(s, r)) / (4 * np.pi)) ** (1 / 3)
        return {"shape": "ball", "width": 2 * r, "width_rule": "diameter", "half_length": r, "R": round(R, 5),
                "triangles": 20 * 4 ** s}
    if "cylinder" in shape:
        c = shape["cylinder"]
        r, length = c.get("radius", 1.0), c.get("length", 3.0)
        kind = "capsule" if c.get("round_ends", False) else "cylinder"
        volume = np.pi * r ** 2 * (length - 2 * r) + 4 / 3 * np.pi * r ** 3 if kind == "capsule" else np.pi * r ** 2 * length
        return {"shape": kind, "width": 2 * r, "width_rule": "diameter", "half_length": length / 2,
                "R": round(float((3 * volume / (4 * np.pi)) ** (1 / 3)), 5)}
    raise ValueError("reference robots are icospheres or cylinders")


def paper_scene(config):
    """(Scene, robot record) of one of the paper's configs."""
    with open(config) as f:
        cfg = yaml.safe_load(f)
    folder = os.path.dirname(config)
    parts = [obstacle_mesh(item, folder) for item in cfg.get("obstacles", [])]
    mesh = meshes.merge([m for m, _ in parts])
    robot = cfg["robot"]
    start, goal = tuple(map(float, robot["start"])), tuple(map(float, robot["goal"]))
    ws = (tuple(map(float, cfg["workspace"]["min"])), tuple(map(float, cfg["workspace"]["max"])))
    axis = tuple(np.subtract(goal, start) / np.linalg.norm(np.subtract(goal, start)))
    cups = [item["cup"] for item in cfg.get("obstacles", []) if "cup" in item]
    formula, note = None, ""
    if len(cups) == 1 and len(parts) == 1:
        formula = cups[0].get("rim_radius", 0.9) * np.cos(np.pi / cups[0].get("segments", 42))
        note = "rim radius x cos(pi / segments)"
    scene = Scene("paper", {"config": os.path.basename(config)}, mesh, ws, start, goal, axis, formula, note)
    scene.notes["mesh_files"] = [p for _, p in parts if p]
    # Only sets the grid step and the first distance cap; the radius itself is measured.
    scene.notes["expected_radius"] = {"many_spheres.yaml": 0.8}.get(os.path.basename(config), 0.5)
    return scene, robot_record(robot)
