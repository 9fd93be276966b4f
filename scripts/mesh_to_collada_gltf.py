#!/usr/bin/python3
"""Writes a triangle OBJ as COLLADA (.dae), glTF (.gltf, buffer embedded) or binary glTF (.glb).

  mesh_to_collada_gltf.py IN.obj OUT.{dae,gltf,glb} [--translate X Y Z]

The format follows OUT's extension. Vertices and triangles are written as they are (no cleanup:
softpath's loader does that), in one mesh under one scene node whose transform is the
translation, so that a reader that ignores node transforms is caught. COLLADA says Z_UP, as
softpath's scenes are (softpath reads coordinates as written either way). Only the standard
library and numpy (through experiments/benchmark/meshes.py's OBJ reader) are used. It made
experiments/envs/STunnel_env.dae (envs/README.md) and tests/geometry/data/ meshes.
"""
import argparse
import base64
import json
import os
import struct
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "experiments", "benchmark"))
from meshes import read_obj  # noqa: E402  (the benchmark generator's OBJ reader)


def collada(vertices, faces, translate, source):
    floats = " ".join(f"{c:.9g}" for v in vertices for c in v)
    indices = " ".join(str(i) for f in faces for i in f)
    return f"""<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset>
    <contributor><authoring_tool>softpath scripts/mesh_to_collada_gltf.py</authoring_tool>
      <source_data>{source}</source_data></contributor>
    <unit name="meter" meter="1"/>
    <up_axis>Z_UP</up_axis>
  </asset>
  <library_geometries>
    <geometry id="mesh" name="mesh">
      <mesh>
        <source id="mesh-positions">
          <float_array id="mesh-positions-array" count="{3 * len(vertices)}">{floats}</float_array>
          <technique_common>
            <accessor source="#mesh-positions-array" count="{len(vertices)}" stride="3">
              <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
            </accessor>
          </technique_common>
        </source>
        <vertices id="mesh-vertices"><input semantic="POSITION" source="#mesh-positions"/></vertices>
        <triangles count="{len(faces)}">
          <input semantic="VERTEX" source="#mesh-vertices" offset="0"/>
          <p>{indices}</p>
        </triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene" name="scene">
      <node id="environment" name="environment">
        <translate>{" ".join(f"{c:.9g}" for c in translate)}</translate>
        <instance_geometry url="#mesh"/>
      </node>
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
"""


def gltf(vertices, faces, translate):
    positions = b"".join(struct.pack("<3f", *v) for v in vertices)
    indices = b"".join(struct.pack("<3I", *f) for f in faces)
    lo = [min(v[k] for v in vertices) for k in range(3)]
    hi = [max(v[k] for v in vertices) for k in range(3)]
    doc = {
        "asset": {"version": "2.0", "generator": "softpath scripts/mesh_to_collada_gltf.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "translation": list(translate)}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "mode": 4}]}],
        "buffers": [{"byteLength": len(positions) + len(indices)}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": len(positions), "target": 34962},
            {"buffer": 0, "byteOffset": len(positions), "byteLength": len(indices), "target": 34963},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": len(vertices), "type": "VEC3",
             "min": lo, "max": hi},
            {"bufferView": 1, "componentType": 5125, "count": 3 * len(faces), "type": "SCALAR"},
        ],
    }
    return doc, positions + indices


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("input")
    ap.add_argument("output")
    ap.add_argument("--translate", nargs=3, type=float, default=[0.0, 0.0, 0.0])
    args = ap.parse_args()
    V, F = read_obj(args.input)
    vertices = [tuple(float(c) for c in v) for v in V]
    faces = [tuple(int(i) for i in f) for f in F]
    if not faces:
        sys.exit(f"{args.input}: no faces")
    source = args.input.split("/")[-1]
    if args.output.endswith(".dae"):
        with open(args.output, "w") as f:
            f.write(collada(vertices, faces, args.translate, source))
    elif args.output.endswith(".gltf"):
        doc, data = gltf(vertices, faces, args.translate)
        doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(data).decode()
        with open(args.output, "w") as f:
            json.dump(doc, f, indent=1)
            f.write("\n")
    elif args.output.endswith(".glb"):
        doc, data = gltf(vertices, faces, args.translate)
        text = json.dumps(doc).encode()
        text += b" " * (-len(text) % 4)
        data += b"\0" * (-len(data) % 4)
        body = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(data), 0x004E4942) + data
        with open(args.output, "wb") as f:
            f.write(struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body)
    else:
        sys.exit(f"{args.output}: the extension must be .dae, .gltf or .glb")
    print(f"{args.output}: {len(vertices)} vertices, {len(faces)} triangles")


if __name__ == "__main__":
    main()
