"""Arrays in and out: shapes, dtypes, and the errors bad arrays raise (never a crash)."""

import numpy as np
import pytest

import spinpaint as sp


def _set(a, index, value):
    a[index] = value
    return a


@pytest.fixture(scope="module")
def sphere():
    return sp.icosphere(4)


def test_outputs_have_the_documented_shapes_and_dtypes(sphere):
    V, F = sphere.V, sphere.F
    assert V.dtype == np.float64 and V.shape == (162, 3)
    assert F.dtype == np.int64 and F.shape == (320, 3)
    rho = 0.5 * np.sin(3 * V[F].mean(axis=1)[:, 0])
    r = sp.apply(V, F, rho)
    assert r.V.dtype == np.float64 and r.V.shape == V.shape
    assert r.q.dtype == np.float64 and r.q.shape == (len(F),)
    assert r.lam.shape == (len(V), 4)
    assert isinstance(r.eigenvalue, float) and isinstance(r.converged, bool) and r.converged
    assert set(r.seconds) == {"update", "total", "setup"}
    assert sp.mean_curvature(V, F).shape == (len(V),)
    assert sp.mean_curvature(V, F, per_face=True).shape == (len(F),)
    assert sp.quasi_conformal_error(V, F, r.V).shape == (len(F),)
    assert sp.bump_rho(V, F, np.zeros(len(V))).shape == (len(F),)
    assert sp.filter_rho(V, F, rho, lowpass=0.01).shape == (len(F),)


def test_faces_as_int32_int64_and_positions_as_float32_or_lists_give_the_same_result(sphere):
    V, F = sphere.V, sphere.F
    rho = 0.5 * np.cos(V[F].mean(axis=1)[:, 2])
    ref = sp.apply(V, F, rho)
    for F2 in (F.astype(np.int32), F.astype(np.uint32), F.tolist()):
        assert np.array_equal(sp.apply(V, F2, rho).V, ref.V)
    assert np.array_equal(sp.apply(V.tolist(), F, rho.tolist()).V, ref.V)
    V32 = V.astype(np.float32)
    assert np.array_equal(sp.apply(V32, F, rho).V, sp.apply(V32.astype(np.float64), F, rho).V)
    # Fortran order and strided views are read as their values.
    assert np.array_equal(sp.apply(np.asfortranarray(V), F[:, :], rho[::1]).V, ref.V)


@pytest.mark.parametrize("make, message", [
    (lambda V, F: (V[:, :2], F), r"V must have shape \(n, 3\), not \(162, 2\)"),
    (lambda V, F: (V[None], F), r"V must have shape \(n, 3\), not \(1, 162, 3\)"),
    (lambda V, F: (V[:0], F[:0]), r"V has no vertices"),
    (lambda V, F: (_set(V, (7, 0), np.nan), F), r"V\[7, 0\] is nan"),
    (lambda V, F: (V, F.astype(float)), r"F must hold integers \(int32 or int64\), not dtype float64"),
    (lambda V, F: (V, F[:, :2]), r"F must have shape \(m, 3\)"),
    (lambda V, F: (V, F[:0]), r"F has no faces"),
    (lambda V, F: (V, np.where(F == F[5, 1], 162, F)), r"F\[\d+, \d\] = 162 is out of range: V has 162 rows"),
    (lambda V, F: (V, -F), r"F\[0, \d\] = -\d+ is out of range"),
    (lambda V, F: (np.full((162, 3), "x"), F), r"V must hold real numbers"),
    (lambda V, F: (None, F), r"V is None"),
])
def test_bad_arrays_raise_value_error_naming_what_and_where(sphere, make, message):
    V, F = make(sphere.V.copy(), sphere.F.copy())
    with pytest.raises(ValueError, match=message):
        sp.Solver(V, F)
    with pytest.raises(ValueError, match=message):
        sp.apply(V, F, np.zeros(320))


def test_infinite_and_huge_coordinates_are_refused(sphere):
    V = sphere.V.copy()
    V[3, 2] = np.inf
    with pytest.raises(ValueError, match=r"V\[3, 2\] is inf"):
        sp.mean_curvature(V, sphere.F)
    V[3, 2] = 1e300
    with pytest.raises(ValueError, match=r"V\[3, 2\] is 1e\+300: every value must be at most 1e\+30 in magnitude"):
        sp.Solver(V, sphere.F)


def test_bad_rho_and_options_raise_value_error(sphere):
    s = sp.Solver(sphere.V, sphere.F)
    with pytest.raises(ValueError, match=r"rho must have one value per face, shape \(320,\), not \(5,\)"):
        s.solve(np.zeros(5))
    with pytest.raises(ValueError, match=r"rho must have one value per face, shape \(320,\), not \(320, 1\)"):
        s.solve(np.zeros((320, 1)))
    rho = np.ones(320)
    rho[17] = np.nan
    with pytest.raises(ValueError, match=r"rho\[17\] is nan"):
        s.solve(rho)
    with pytest.raises(ValueError, match="unknown variant 'eq9'"):
        s.solve(np.zeros(320), variant="eq9")
    with pytest.raises(ValueError, match="unknown place"):
        s.solve(np.zeros(320), place="middle")
    with pytest.raises(ValueError, match="boundary is 'free', 'keep'"):
        s.solve(np.zeros(320), boundary="rotate:x")
    with pytest.raises(ValueError, match="tolerance must be a positive number"):
        s.solve(np.zeros(320), tolerance=0)
    with pytest.raises(ValueError, match="max_iterations must be a positive integer"):
        s.solve(np.zeros(320), max_iterations=0)
    with pytest.raises(ValueError, match="boundary_edges is 'soft', 'exact' or 'weighted:K'"):
        s.solve(np.zeros(320), boundary_edges="weighted:-1")
    # A closed mesh has no boundary vertices: a target array has 0 rows.
    with pytest.raises(ValueError, match=r"one target tangent per boundary vertex, shape \(0, 3\)"):
        s.solve(np.ones(320), boundary=np.ones((3, 3)))
    with pytest.raises(ValueError, match=r"V2 must have the rows of V"):
        sp.quasi_conformal_error(sphere.V, sphere.F, sphere.V[:10])
    with pytest.raises(ValueError, match=r"g must have one value per vertex"):
        sp.bump_rho(sphere.V, sphere.F, np.zeros(5))
    with pytest.raises(ValueError, match="give at most one of lowpass, highpass, unsharp"):
        sp.filter_rho(sphere.V, sphere.F, np.zeros(320), lowpass=1, highpass=1)
    # The solver is still fine after every refusal.
    assert s.solve(0.3 * sphere.V[sphere.F].mean(axis=1)[:, 0]).converged


def test_a_mesh_with_problems_raises_mesh_error_with_its_problems(sphere):
    F = sphere.F.copy()
    F[1] = [F[1, 0], F[1, 0], F[1, 1]]  # repeats a vertex
    with pytest.raises(sp.MeshError) as e:
        sp.Solver(sphere.V, F)
    assert isinstance(e.value, ValueError) and isinstance(e.value, sp.InputError)
    assert "repeats vertex" in str(e.value) and "spinpaint.repair fixes these" in str(e.value)
    (p,) = e.value.problems
    assert p["kind"] == "repeated_vertex" and p["count"] == 1
    assert p["examples"][0]["faces"] == [1] and p["examples"][0]["vertices"] == [int(F[1, 0])]
    # mesh_info describes it all the same.
    info = sp.mesh_info(sphere.V, F)
    assert not info["solvable"] and info["problems"][0]["kind"] == "repeated_vertex"
    assert info["boundary_loops"] is None and info["genus"] is None


def test_mesh_errors_from_files_name_the_line():
    from conftest import DATA
    mesh = sp.read_mesh(DATA / "zero_area.obj")
    assert mesh.problems and not mesh.solvable
    with pytest.raises(sp.MeshError) as e:
        sp.Solver(mesh.V, mesh.F)
    # The file's polygon that repeats a vertex is out of the file's topology; as triangles of F it is in.
    assert {"zero_area", "repeated_vertex"} <= {p["kind"] for p in mesh.problems}
    assert {"zero_area", "repeated_vertex"} <= {p["kind"] for p in e.value.problems}
    assert mesh.problems[0]["examples"][0]["line"] > 0  # read from a file: the line of the face
