"""Checks, in Blender, a .blend saved by scripts/blender_import.py against the run's PLY frames.

  blender -b -y FILE.blend --python-exit-code 1 -P tests/viewers/blender_check.py -- RUN SCRIPTS_DIR

Every frame's mesh: the positions, every PLY property as a point attribute of the same values,
the velocity and phase velocities as vectors, alpha_NAME by the phase names, the PLY colours as
the colour attribute Col; and the frame handler (run from the .blend's text block) showing frame
i at scene frame i + 1.
"""
import json
import os
import sys

import bpy
import numpy as np

run, scripts = sys.argv[sys.argv.index("--") + 1:][:2]
sys.path.insert(0, scripts)
from blender_import import read_ply  # noqa: E402

with open(os.path.join(run, "scene.json")) as f:
    scene_json = json.load(f)
phase_names = [p["name"] for p in scene_json["phases"]]
files = sorted(f for f in os.listdir(os.path.join(run, "frames")) if f.endswith(".ply"))
obj = bpy.data.objects["mixsph_" + scene_json["name"]]
meshes = list(obj["mixsph_meshes"])
assert len(meshes) == len(files) > 1, (len(meshes), len(files))


def values(mesh, name, width=1, key="value"):
    attr = mesh.attributes[name]
    out = np.empty(len(attr.data) * width, dtype=np.int32 if attr.data_type == "INT" else np.float32)
    attr.data.foreach_get(key, out)
    return out.reshape(-1, width) if width > 1 else out


checked = 0
for file, mesh_name in zip(files, meshes):
    names, data, _ = read_ply(os.path.join(run, "frames", file))
    mesh = bpy.data.meshes[mesh_name]
    n = len(data)
    assert len(mesh.vertices) == n, (file, len(mesh.vertices), n)
    co = np.empty(3 * n, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    xyz = np.stack([data["x"], data["y"], data["z"]], axis=1).astype(np.float32)
    assert np.array_equal(co.reshape(-1, 3), xyz), file
    for prop in names:
        if prop in ("x", "y", "z", "red", "green", "blue"):
            continue
        assert prop in mesh.attributes, (file, prop)
        got = values(mesh, prop)
        want = data[prop].astype(np.int64 if data.dtype[prop].kind in "iu" else np.float32)
        assert np.array_equal(got.astype(want.dtype), want), (file, prop)
        checked += 1
    v = values(mesh, "velocity", 3, "vector").astype(np.float32)
    assert np.array_equal(v[:, 0], data["vx"]) and np.array_equal(v[:, 2], data["vz"]), file
    for k, name in enumerate(phase_names):
        assert np.array_equal(values(mesh, "alpha_" + name).astype(np.float32), data[f"alpha_{k}"]), (file, name)
        u = values(mesh, f"u_{k}", 3, "vector").astype(np.float32)
        assert np.array_equal(u[:, 1], data[f"u_{k}_y"]), (file, k)
    colors = mesh.color_attributes["Col"]
    assert colors.domain == "POINT" and colors.data_type == "BYTE_COLOR", file
    rgba = np.empty(4 * n, dtype=np.float32)
    colors.data.foreach_get("color_srgb", rgba)
    rgb = np.rint(rgba.reshape(-1, 4)[:, :3] * 255)
    want = np.stack([data["red"], data["green"], data["blue"]], axis=1).astype(np.float64)
    assert np.abs(rgb - want).max() <= 1, (file, np.abs(rgb - want).max())

scene = bpy.context.scene
assert (scene.frame_start, scene.frame_end) == (1, len(meshes)), (scene.frame_start, scene.frame_end)
for i in (len(meshes), 2, 1):
    scene.frame_set(i)
    assert obj.data.name == meshes[i - 1], (i, obj.data.name)
print(f"blender_check.py: {len(files)} frames, {checked} attributes equal to the PLY properties, "
      f"colours and frame switching ok")
