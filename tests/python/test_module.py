"""The Python module (python/mixsph_module.cpp): what it reads is what the program writes.

Run by ctest (PythonModule) with PYTHONPATH at the built module and MIXSPH_BINARY,
MIXSPH_SOURCE_DIR set; by hand: PYTHONPATH=build/python MIXSPH_BINARY=build/mixsph
MIXSPH_SOURCE_DIR=. python3 -m pytest tests/python
"""
import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import mixsph

SOURCE = pathlib.Path(os.environ.get("MIXSPH_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
BINARY = os.environ.get("MIXSPH_BINARY", str(SOURCE / "build" / "mixsph"))
sys.path.insert(0, str(SOURCE / "tests"))
from read_ply import read_ply  # noqa: E402

# Emitter, walls from a solid of revolution and controls: all built from the scene by the library.
FILTRATION = SOURCE / "scenes" / "filtration_small.json"
TRANSPORT = SOURCE / "scenes" / "transport_small.json"
STEPS = 300


def program_frame(tmp_path, scene, steps, extra=()):
    """The last PLY frame of `mixsph run SCENE --steps N` (1 thread; VTU beside it): its path and (names, rows)."""
    out = tmp_path / "run"
    subprocess.run([BINARY, "run", str(scene), "--steps", str(steps), "--threads", "1", "--format", "ply,vtu",
                    "-o", str(out), "-q", *extra], check=True)
    last = sorted((out / "frames").glob("frame_*.ply"))[-1]
    return last, read_ply(last)


def in_id_order(sim):
    """The module's arrays (copied), permuted from the solver's sorted order into id order."""
    order = np.argsort(sim.ids, kind="stable")
    x, y, z = sim.positions
    return {"ids": np.array(sim.ids)[order], "x": np.stack([x, y, z], axis=1)[order],
            "alpha": np.array(sim.alpha)[order], "uk": np.array(sim.phase_velocities)[order],
            "u": np.array(sim.velocity)[order], "rho": np.array(sim.density)[order]}


def test_arrays_equal_the_programs_frame(tmp_path):
    sim = mixsph.Simulation(FILTRATION, threads=1)
    sim.step(STEPS)
    assert sim.steps == STEPS
    last, (names, rows) = program_frame(tmp_path, FILTRATION, STEPS)
    frame = np.array(rows, dtype=np.float64)
    col = {n: frame[:, i] for i, n in enumerate(names)}
    mine = in_id_order(sim)
    n = sim.particle_count
    assert n > 0 and len(rows) == n
    K = len(sim.phase_names)
    assert mine["alpha"].shape == (n, K) and mine["uk"].shape == (n, K, 3)
    # The frame holds float32: the fields, in float (or rounded from double), must equal it exactly.
    f32 = lambda a: np.asarray(a, dtype=np.float32).astype(np.float64)  # noqa: E731
    np.testing.assert_array_equal(mine["ids"], col["id"])
    for d, name in enumerate("xyz"):
        np.testing.assert_array_equal(f32(mine["x"][:, d]), col[name])
        np.testing.assert_array_equal(f32(mine["u"][:, d]), col["v" + name])
    np.testing.assert_array_equal(f32(mine["rho"]), col["density"])
    for k in range(K):
        np.testing.assert_array_equal(f32(mine["alpha"][:, k]), col[f"alpha_{k}"])
        for d, name in enumerate("xyz"):
            np.testing.assert_array_equal(f32(mine["uk"][:, k, d]), col[f"u_{k}_{name}"])
    # And the module writes the same frames, byte for byte.
    sim.write_ply(tmp_path / "mine.ply")
    assert (tmp_path / "mine.ply").read_bytes() == last.read_bytes()
    sim.write_vtu(tmp_path / "mine.vtu")
    assert (tmp_path / "mine.vtu").read_bytes() == last.with_suffix(".vtu").read_bytes()


def test_arrays_view_the_solver_without_copying():
    sim = mixsph.Simulation(TRANSPORT, threads=1)
    a = sim.alpha
    assert not a.flags.owndata and not a.flags.writeable
    with pytest.raises(ValueError):
        a[0, 0] = 0.5
    # Two reads share the solver's memory, and the view holds the simulation alive.
    assert np.shares_memory(a, sim.alpha)
    x = sim.positions[0]
    assert np.shares_memory(x, sim.positions[0])
    del sim
    assert np.isfinite(x).all() and np.isfinite(a).all()


def test_fractions_sum_to_one_and_volumes_match_diagnostics():
    sim = mixsph.Simulation(TRANSPORT, threads=1)
    sim.step(50)
    alpha = np.array(sim.alpha, dtype=np.float64)
    np.testing.assert_allclose(alpha.sum(axis=1), 1.0, atol=1e-5)
    d = sim.diagnostics()
    volume = alpha.sum(axis=0) * sim.spacing ** 3
    np.testing.assert_allclose(volume, d["volume"], rtol=1e-9)
    assert d["particles"] == sim.particle_count


def test_a_dict_with_overrides_is_the_file(tmp_path):
    overrides = ["model.drag.coefficient=0.02", "time.end=0.02"]
    from_file = mixsph.Simulation(TRANSPORT, overrides=overrides, threads=1)
    doc = json.loads(TRANSPORT.read_text())
    from_dict = mixsph.Simulation(doc, overrides=overrides, threads=1, base_dir=str(TRANSPORT.parent))
    assert from_dict.end_time == pytest.approx(0.02)
    steps = from_file.advance_to(from_file.end_time)
    assert from_dict.advance_to(from_dict.end_time) == steps and steps > 0
    assert abs(from_file.time - 0.02) <= 0.5 * from_file.dt
    for a, b in zip(in_id_order(from_file).values(), in_id_order(from_dict).values()):
        np.testing.assert_array_equal(a, b)


def test_bad_scenes_raise_input_error_naming_the_place(tmp_path):
    with pytest.raises(mixsph.InputError, match="no_such.json"):
        mixsph.Simulation(tmp_path / "no_such.json")
    doc = json.loads(TRANSPORT.read_text())
    doc["phases"][0]["density"] = -1
    with pytest.raises(mixsph.InputError, match=r"<dict>: phases\[0\]\.density"):
        mixsph.Simulation(doc)
    with pytest.raises(mixsph.InputError, match=r"transport_small.json: model\.drag\.coefficient"):
        mixsph.Simulation(TRANSPORT, overrides=["model.drag.coefficient=-3"])
    with pytest.raises(TypeError):
        mixsph.Simulation(42)
