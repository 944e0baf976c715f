"""Loads a mixsph run folder into Blender as an animated point cloud.

Runs in Blender's Python (3.x):

  blender -b -P scripts/blender_import.py -- RUN [--every N] [--first N] [--last N]
          [--radius R] [--save FILE.blend]
  blender -P scripts/blender_import.py -- RUN           (with the interface)

Every PLY frame of RUN/frames becomes a mesh of vertices only, each vertex carrying every PLY
property as a named point attribute (x, y, z, vx ... density, pressure, alpha_K, u_K_x ..., id)
and, grouped as vectors, `velocity` and `u_K`, the fractions also as `alpha_NAME` with the
phase names of RUN/scene.json, and the PLY colours as the colour attribute `Col`: all of them
readable in geometry nodes (Named Attribute) and in shaders (Attribute node). One object,
`mixsph_SCENE`, shows frame i of the run at scene frame i + 1 (a frame-change handler swaps its
mesh; the meshes are stored in the .blend, and the handler is kept in a text block that runs when
the file is opened, once scripts are allowed). The scene's frame rate and range follow the run.
"""
import argparse
import json
import os
import struct
import sys

import bpy
import numpy as np

PLY_TYPES = {"float": "<f4", "double": "<f8", "uint": "<u4", "int": "<i4", "uchar": "u1", "char": "i1",
             "ushort": "<u2", "short": "<i2"}


def read_ply(path):
    """A binary little-endian PLY of vertices: (names, structured array, comments)."""
    with open(path, "rb") as f:
        if f.readline().strip() != b"ply":
            raise ValueError(f"{path}: not a PLY file")
        fields, count, comments = [], 0, []
        while True:
            line = f.readline()
            if not line:
                raise ValueError(f"{path}: the header has no end_header")
            parts = line.decode("ascii", "replace").split()
            if not parts:
                continue
            if parts[0] == "end_header":
                break
            if parts[0] == "format" and parts[1] != "binary_little_endian":
                raise ValueError(f"{path}: format {parts[1]} (mixsph writes binary_little_endian)")
            if parts[0] == "comment":
                comments.append(" ".join(parts[1:]))
            if parts[0] == "element" and parts[1] == "vertex":
                count = int(parts[2])
            if parts[0] == "property":
                if parts[1] not in PLY_TYPES:
                    raise ValueError(f"{path}: property type {parts[1]} not supported")
                fields.append((parts[2], PLY_TYPES[parts[1]]))
        dtype = np.dtype(fields)
        data = np.frombuffer(f.read(dtype.itemsize * count), dtype=dtype, count=count)
    return [n for n, _ in fields], data, comments


def frame_mesh(name, names, data, phase_names):
    """A mesh of vertices only with every property as a point attribute."""
    mesh = bpy.data.meshes.new(name)
    n = len(data)
    mesh.vertices.add(n)
    xyz = np.stack([data["x"], data["y"], data["z"]], axis=1).astype(np.float32)
    mesh.vertices.foreach_set("co", xyz.ravel())
    for prop in names:
        if prop in ("x", "y", "z", "red", "green", "blue"):
            continue
        kind = "INT" if data.dtype[prop].kind in "iu" else "FLOAT"
        attr = mesh.attributes.new(prop, kind, "POINT")
        values = data[prop].astype(np.int32 if kind == "INT" else np.float32)
        attr.data.foreach_set("value", values)
    vectors = {"velocity": ("vx", "vy", "vz")}
    k = 0
    while f"alpha_{k}" in names:
        vectors[f"u_{k}"] = (f"u_{k}_x", f"u_{k}_y", f"u_{k}_z")
        if k < len(phase_names):
            attr = mesh.attributes.new(f"alpha_{phase_names[k]}", "FLOAT", "POINT")
            attr.data.foreach_set("value", data[f"alpha_{k}"].astype(np.float32))
        k += 1
    for vname, parts in vectors.items():
        if all(p in names for p in parts):
            attr = mesh.attributes.new(vname, "FLOAT_VECTOR", "POINT")
            attr.data.foreach_set("vector", np.stack([data[p] for p in parts], axis=1).astype(np.float32).ravel())
    if all(c in names for c in ("red", "green", "blue")):
        rgba = np.ones((n, 4), dtype=np.float32)
        for d, c in enumerate(("red", "green", "blue")):
            rgba[:, d] = data[c].astype(np.float32) / 255.0
        colors = mesh.color_attributes.new("Col", "BYTE_COLOR", "POINT")
        # The PLY's bytes are sRGB, as the attribute's bytes are: set them as such (`color` is
        # scene linear, and would be encoded again).
        colors.data.foreach_set("color_srgb", rgba.ravel())
    mesh.update()
    mesh.use_fake_user = True  # kept in the .blend while no object shows it
    return mesh


HANDLER = '''# mixsph: shows frame i of the run at scene frame i + 1 (scripts/blender_import.py).
import bpy
from bpy.app.handlers import persistent


@persistent
def mixsph_frame(scene, *_):
    for obj in bpy.data.objects:
        meshes = obj.get("mixsph_meshes")
        if not meshes:
            continue
        i = min(max(scene.frame_current - 1, 0), len(meshes) - 1)
        mesh = bpy.data.meshes.get(meshes[i])
        if mesh is not None and obj.data != mesh:
            obj.data = mesh


for h in list(bpy.app.handlers.frame_change_pre):
    if getattr(h, "__name__", "") == "mixsph_frame":
        bpy.app.handlers.frame_change_pre.remove(h)
bpy.app.handlers.frame_change_pre.append(mixsph_frame)
'''


def main(argv):
    p = argparse.ArgumentParser(prog="blender_import.py")
    p.add_argument("run", help="output folder of mixsph run (frames/*.ply, scene.json)")
    p.add_argument("--every", type=int, default=1, help="every N-th frame")
    p.add_argument("--first", type=int, default=0, help="first frame")
    p.add_argument("--last", type=int, help="last frame (default: the run's last)")
    p.add_argument("--radius", type=float, help="point radius in m (default: half the particle spacing)")
    p.add_argument("--save", help="save the .blend here")
    args = p.parse_args(argv)

    scene_file = os.path.join(args.run, "scene.json")
    if not os.path.isfile(scene_file):
        sys.exit(f"blender_import.py: {args.run}: no scene.json (not the folder of a mixsph run)")
    with open(scene_file) as f:
        run_scene = json.load(f)
    frames_dir = os.path.join(args.run, "frames")
    files = sorted(f for f in os.listdir(frames_dir) if f.startswith("frame_") and f.endswith(".ply")) \
        if os.path.isdir(frames_dir) else []
    if not files:
        sys.exit(f"blender_import.py: {frames_dir}: no PLY frames (the run's output.formats needs \"ply\")")
    last = len(files) - 1 if args.last is None else min(args.last, len(files) - 1)
    chosen = files[args.first:last + 1:max(args.every, 1)]
    phase_names = [ph["name"] for ph in run_scene.get("phases", [])]
    name = run_scene.get("name", "run")

    meshes = []
    for i, file in enumerate(chosen):
        names, data, _ = read_ply(os.path.join(frames_dir, file))
        meshes.append(frame_mesh(f"mixsph_{name}_{file[6:11]}", names, data, phase_names).name)
        print(f"blender_import.py: {file}: {len(data)} points", flush=True)

    obj = bpy.data.objects.new(f"mixsph_{name}", bpy.data.meshes[meshes[0]])
    obj["mixsph_meshes"] = meshes
    obj["mixsph_run"] = os.path.abspath(args.run)
    bpy.context.scene.collection.objects.link(obj)
    spacing = run_scene.get("particles", {}).get("spacing", 0.01)
    obj["mixsph_point_radius"] = args.radius or 0.5 * spacing

    text = bpy.data.texts.get("mixsph_frames.py") or bpy.data.texts.new("mixsph_frames.py")
    text.from_string(HANDLER)
    text.use_module = True  # runs when the .blend is opened (with scripts allowed)
    exec(compile(HANDLER, "mixsph_frames.py", "exec"), {"__name__": "mixsph_frames"})

    scene = bpy.context.scene
    rate = run_scene.get("time", {}).get("frame_rate", 25)
    scene.render.fps = max(1, round(rate / max(args.every, 1)))
    scene.frame_start, scene.frame_end = 1, len(meshes)
    scene.frame_set(1)
    if args.save:
        bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(args.save))
        print(f"blender_import.py: saved {args.save}")
    print(f"blender_import.py: {len(meshes)} frames of {name} as object {obj.name}")


if __name__ == "__main__":
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    main(argv)
