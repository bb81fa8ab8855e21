"""read_mesh on every format (PLY, STL, OFF written here with numpy, not by SpinPaint) and write_mesh to .ply
and .glb, read back."""

import numpy as np

import spinpaint as sp
from conftest import DEMO


def _stl_ascii(V, F):
    lines = ["solid numpy"]
    for f in F:
        lines += ["facet normal 0 0 0", "outer loop"]
        lines += [f"vertex {V[i][0]!r} {V[i][1]!r} {V[i][2]!r}" for i in f]
        lines += ["endloop", "endfacet"]
    return "\n".join(lines + ["endsolid numpy", ""])


def _demo_float():
    mesh = sp.read_mesh(DEMO / "demo.obj")
    mesh.V = mesh.V.astype(np.float32).astype(np.float64)  # what STL and glTF hold exactly
    return mesh


def test_numpy_written_ply_off_stl_read_back(tmp_path):
    mesh = _demo_float()
    V, F = mesh.V, mesh.F
    header = (f"ply\nformat binary_big_endian 1.0\nelement vertex {len(V)}\nproperty double x\nproperty double y\n"
              f"property double z\nelement face {len(F)}\nproperty list uchar int vertex_indices\nend_header\n")
    faces = np.zeros(len(F), dtype=[("n", "u1"), ("i", ">i4", 3)])
    faces["n"], faces["i"] = 3, F
    (tmp_path / "np.ply").write_bytes(header.encode() + V.astype(">f8").tobytes() + faces.tobytes())
    off = f"OFF\n{len(V)} {len(F)} 0\n" + "".join(f"{x!r} {y!r} {z!r}\n" for x, y, z in V)
    (tmp_path / "np.off").write_text(off + "".join(f"3 {a} {b} {c}\n" for a, b, c in F))
    tri = np.zeros(len(F), dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])
    tri["v"] = V[F]
    (tmp_path / "np.stl").write_bytes(b"\0" * 80 + np.uint32(len(F)).tobytes() + tri.tobytes())
    (tmp_path / "np_ascii.stl").write_text(_stl_ascii(V, F))
    for name in ("np.ply", "np.off"):
        m = sp.read_mesh(tmp_path / name)
        assert np.array_equal(m.V, V) and np.array_equal(m.F, F), name
    for name in ("np.stl", "np_ascii.stl"):  # welded by exact position: the same surface, vertices renumbered
        m = sp.read_mesh(tmp_path / name)
        assert m.V.shape == V.shape and np.array_equal(m.V[m.F], V[F]), name
        assert m.info["genus"] == 0 and m.info["boundary_loops"] == 0


def test_write_mesh_ply_and_glb(tmp_path):
    mesh = _demo_float()
    sp.write_mesh(tmp_path / "out.ply", mesh)
    sp.write_mesh(tmp_path / "out.glb", mesh)
    p = sp.read_mesh(tmp_path / "out.ply")
    assert np.array_equal(p.V, mesh.V) and np.array_equal(p.F, mesh.F)
    assert np.array_equal(p.UV[p.FUV], mesh.UV[mesh.FUV]) and p.materials[0]["texture"]
    g = sp.read_mesh(tmp_path / "out.glb")
    assert np.array_equal(g.V, mesh.V) and np.array_equal(g.F, mesh.F)
    assert np.allclose(g.UV[g.FUV], mesh.UV[mesh.FUV], atol=1e-6) and g.materials[0]["texture"]
    # From arrays, without UVs.
    sp.write_mesh(tmp_path / "arrays.ply", mesh.V, mesh.F)
    a = sp.read_mesh(tmp_path / "arrays.ply")
    assert np.array_equal(a.V, mesh.V) and a.UV is None
