"""Reading, writing, repairing and generating meshes."""

import numpy as np
import pytest

import spinpaint as sp
from conftest import DATA, DEMO


def test_the_demo_reads_with_its_uvs_materials_and_info():
    mesh = sp.read_mesh(DEMO / "demo.obj")
    assert mesh.V.shape == (6146, 3) and mesh.F.shape == (12288, 3) and mesh.F.dtype == np.int64
    assert mesh.UV.shape[1] == 2 and mesh.FUV.shape == mesh.F.shape and mesh.FUV.max() < len(mesh.UV)
    assert mesh.materials[0]["name"] == "demo" and mesh.materials[0]["texture"].endswith("demo_texture.png")
    assert (mesh.face_material == 0).all() and mesh.solvable and mesh.problems == []
    assert mesh.info["genus"] == 0 and mesh.info["boundary_loops"] == 0 and mesh.info["has_uv"]
    assert "6146 vertices" in repr(mesh)


def test_a_mesh_written_and_read_back_is_the_same_bit_for_bit(tmp_path):
    mesh = sp.read_mesh(DEMO / "demo.obj")
    mesh.V = mesh.V * 1.5 + np.sin(np.arange(mesh.V.size)).reshape(-1, 3) * 1e-3
    sp.write_mesh(tmp_path / "out.obj", mesh)
    back = sp.read_mesh(tmp_path / "out.obj")
    assert np.array_equal(back.V, mesh.V) and np.array_equal(back.F, mesh.F)
    assert np.array_equal(back.UV, mesh.UV) and np.array_equal(back.FUV, mesh.FUV)
    assert back.materials[0]["texture"] == mesh.materials[0]["texture"]  # the library named relative to the copy
    # From arrays: triangles, without UVs, or with them.
    sp.write_mesh(tmp_path / "arrays.obj", mesh.V, mesh.F)
    a = sp.read_mesh(tmp_path / "arrays.obj")
    assert np.array_equal(a.V, mesh.V) and np.array_equal(a.F, mesh.F) and a.UV is None and a.materials == []
    sp.write_mesh(tmp_path / "tuple.obj", (mesh.V, mesh.F), UV=mesh.UV, FUV=mesh.FUV)
    t = sp.read_mesh(tmp_path / "tuple.obj")
    assert np.array_equal(t.UV[t.FUV], mesh.UV[mesh.FUV])
    # Changed faces: the arrays' triangles are written.
    changed = mesh.copy()
    changed.F = changed.F[:, [0, 2, 1]]
    sp.write_mesh(tmp_path / "flipped.obj", changed)
    assert np.array_equal(sp.read_mesh(tmp_path / "flipped.obj").F, changed.F)


def test_polygons_are_triangles_of_f_and_stay_polygons_on_output(tmp_path):
    (tmp_path / "quads.obj").write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nv 5 5 5\n"
                                        "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 2 0\nvt 2 1\n"
                                        "f 1/1 2/2 3/3 4/4\nf 2/2 5/5 6/6 3/3\n")
    mesh = sp.read_mesh(tmp_path / "quads.obj")
    assert mesh.F.shape == (4, 3) and list(mesh.face_polygon) == [0, 0, 1, 1]
    assert mesh.info["unused_vertices"] == 1 and mesh.info["polygons"] == 2
    assert np.array_equal(mesh.UV[mesh.FUV], mesh.V[mesh.F][:, :, :2])  # each corner its own vt
    sp.write_mesh(tmp_path / "out.obj", mesh)
    faces = [line for line in (tmp_path / "out.obj").read_text().splitlines() if line.startswith("f ")]
    assert len(faces) == 2 and len(faces[0].split()) == 5


def test_read_errors_and_unsupported_formats(tmp_path):
    with pytest.raises(sp.InputError, match="not found"):
        sp.read_mesh(tmp_path / "missing.obj")
    (tmp_path / "bad.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")
    with pytest.raises(sp.InputError, match=r"bad.obj:4"):
        sp.read_mesh(tmp_path / "bad.obj")
    for name in ("mesh.ply", "mesh.stl", "mesh.off", "mesh.glb", "mesh"):
        (tmp_path / name).write_bytes(b"\x00\x01 not a mesh")
        with pytest.raises(sp.InputError, match=r"OBJ, PLY, STL, OFF, glTF|STL"):
            sp.read_mesh(tmp_path / name)
    mesh = sp.icosphere(2)
    with pytest.raises(sp.InputError, match=r"writing \.stl is not supported; spinpaint writes \.obj, \.ply, \.glb"):
        sp.write_mesh(tmp_path / "x.stl", mesh)
    with pytest.raises(sp.WriteError, match="does not exist"):
        sp.write_mesh(tmp_path / "no" / "x.obj", mesh)
    assert isinstance(sp.WriteError("x"), OSError)
    assert sp.formats() == {"obj": (".obj",), "ply": (".ply",), "stl": (".stl",), "off": (".off",),
                            "gltf": (".gltf", ".glb")}


def test_repair_fixes_what_stops_the_solve_and_reports_it():
    mesh = sp.read_mesh(DATA / "zero_area.obj")
    assert not mesh.solvable
    fixed = sp.repair(mesh)
    assert fixed.solvable and fixed.repair_report["problems_after"] == []
    assert fixed.repair_report["problems_before"] and fixed.repair_report["steps"]
    assert fixed.repair_report["dropped_zero_area_triangles"] > 0
    sp.Solver(fixed.V, fixed.F)  # solvable now
    split = sp.read_mesh(DATA / "duplicate_seams.obj")
    welded = sp.repair(split, weld=True)
    assert welded.repair_report["welded_vertices"] > 0 and welded.repair_report["options"]["weld"]
    parts = sp.repair((sp.read_mesh(DATA / "two_parts.obj").V, sp.read_mesh(DATA / "two_parts.obj").F),
                      largest_part=True)
    assert parts.repair_report["parts_after"] == 1
    with pytest.raises(ValueError, match="weld_tolerance"):
        sp.repair(mesh, weld_tolerance=2)


def test_generated_spheres():
    for mesh, v, f in [(sp.icosphere(5), 252, 500), (sp.cube_sphere(4), 98, 192), (sp.textured_sphere(4), 98, 192)]:
        assert mesh.V.shape == (v, 3) and mesh.F.shape == (f, 3) and mesh.solvable
        assert np.allclose(np.linalg.norm(mesh.V, axis=1), 1)
    uv = sp.uv_sphere(16, 8)
    assert uv.UV is not None and uv.info["genus"] == 0
    with pytest.raises(ValueError, match="n must be in"):
        sp.icosphere(0)
    with pytest.raises(ValueError, match="must be even"):
        sp.textured_sphere(5)
