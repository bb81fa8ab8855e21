"""The same input gives the CLI's numbers: spinpaint-cli apply/filter/project/flow/stats --json and their OBJ and
rho files (written at full precision) against the module, to 1e-12."""

import warnings

import numpy as np
import pytest

import spinpaint as sp
from conftest import DEMO

TOL = 1e-12


def close(a, b, tol=TOL):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape
    return np.max(np.abs(a - b), initial=0.0) <= tol * max(1.0, np.max(np.abs(b), initial=0.0))


def same_result(j, out_obj, r):
    out = sp.read_mesh(out_obj)
    assert close(out.V, r.V), np.abs(out.V - r.V).max()
    for key, value in [("eigenvalue", r.eigenvalue), ("eigen_residual", r.residual), ("q_mean", r.q_mean),
                       ("q_max", r.q_max), ("poisson_residual", r.poisson_residual),
                       ("integrability_residual", r.integrability_residual), ("residual_floor", r.residual_floor)]:
        assert close(value, j[key]), (key, value, j[key])
    assert j["iterations"] == r.iterations and j["converged"] == r.converged


@pytest.fixture(scope="module")
def demo():
    return sp.read_mesh(DEMO / "demo.obj")


@pytest.fixture(scope="module")
def cap():
    return sp.read_mesh(DEMO / "demo_cap.obj")


@pytest.mark.parametrize("variant, place", [("standard", "original"), ("generalized", "original"),
                                            ("spinxform", "unit")])
def test_apply_with_a_rho_image_equals_the_cli(cli, tmp_path, demo, variant, place):
    out = tmp_path / "out.obj"
    j = cli("apply", DEMO / "demo.obj", "--rho-image", DEMO / "demo_rho.png", "--scale", 4, "--variant", variant,
            "--place", place, "-o", out, "--json")
    rho = sp.rho_from_image(demo, DEMO / "demo_rho.png", 4)
    assert close(rho.min(), j["rho_min"]) and close(rho.max(), j["rho_max"])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sp.SpinPaintWarning)  # SpinXForm's 3 iterations are not conformal
        r = sp.apply(demo.V, demo.F, rho, variant=variant, place=place)
    same_result(j, out, r)
    # A Solver's first solve is the same solve.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sp.SpinPaintWarning)
        r2 = sp.Solver(demo.V, demo.F).solve(rho, variant=variant, place=place)
    assert np.array_equal(r2.V, r.V)


@pytest.mark.parametrize("boundary", ["keep", "rotate:20", "flatten", "free"])
def test_apply_on_an_open_mesh_with_a_rho_file_and_each_boundary_equals_the_cli(cli, tmp_path, cap, boundary):
    c = cap.V[cap.F].mean(axis=1)
    rho = 2.0 * np.exp(-((c[:, 0] - 0.2) ** 2 + (c[:, 2] - 0.1) ** 2) / 0.05)
    np.savetxt(tmp_path / "rho.txt", rho, fmt="%.17g")
    out = tmp_path / "out.obj"
    j = cli("apply", DEMO / "demo_cap.obj", "--rho-file", tmp_path / "rho.txt", "--boundary", boundary, "-o", out,
            "--json")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        r = sp.apply(cap.V, cap.F, rho, boundary=boundary)
    same_result(j, out, r)
    # The CLI warns of the free boundary on an open mesh; so does the module.
    assert any("free (natural) boundary" in str(w.message) for w in caught) == (boundary == "free")


def test_a_tangent_file_and_the_same_targets_as_an_array_equal_the_cli(cli, tmp_path, cap):
    solver = sp.Solver(cap.V, cap.F)
    T = solver.boundary_tangents()
    angle = np.linspace(0, 2 * np.pi, len(T), endpoint=False)
    N = np.array([0.0, 1.0, 0.0])
    targets = T * np.cos(0.3 * np.sin(angle))[:, None] + np.cross(N, T) * np.sin(0.3 * np.sin(angle))[:, None]
    with open(tmp_path / "t.txt", "w") as f:
        for v, t in zip(solver.boundary_vertices, targets):
            f.write(f"{v + 1} {t[0]!r} {t[1]!r} {t[2]!r}\n")
    rho = np.full(len(cap.F), 0.5)
    np.savetxt(tmp_path / "rho.txt", rho, fmt="%.17g")
    tangents = f"file:{tmp_path / 't.txt'}"
    j = cli("apply", DEMO / "demo_cap.obj", "--rho-file", tmp_path / "rho.txt", "--boundary", tangents, "-o",
            tmp_path / "out.obj", "--json")
    same_result(j, tmp_path / "out.obj", sp.apply(cap.V, cap.F, rho, boundary=tangents))
    same_result(j, tmp_path / "out.obj", sp.Solver(cap.V, cap.F).solve(rho, boundary=targets))


def test_the_identity_is_the_cli_s_too(cli, tmp_path, demo):
    j = cli("apply", DEMO / "demo.obj", "--rho-const", 0.75, "-o", tmp_path / "out.obj", "--json")
    r = sp.apply(demo.V, demo.F, np.full(len(demo.F), 0.75))
    assert r.identity and np.array_equal(r.V, demo.V)
    same_result(j, tmp_path / "out.obj", r)


def test_filter_equals_the_cli(cli, tmp_path, demo):
    rho = sp.rho_from_image(demo, DEMO / "demo_rho.png", 5)
    for args, kwargs in [(["--lowpass", 0.01], {"lowpass": 0.01}), (["--highpass", 0.02], {"highpass": 0.02}),
                         (["--unsharp", "1.5,0.01", "--gain", 0.5, "--invert", "--clamp", "-1,2"],
                          {"unsharp": (1.5, 0.01), "gain": 0.5, "invert": True, "clamp": (-1, 2)})]:
        cli("filter", DEMO / "demo.obj", "--rho-image", DEMO / "demo_rho.png", *args, "-o", tmp_path / "f.txt")
        assert close(sp.filter_rho(demo.V, demo.F, rho, **kwargs), np.loadtxt(tmp_path / "f.txt")), args


def test_project_flow_and_stats_equal_the_cli(cli, tmp_path, cap):
    target = cap.V * [1.3, 0.8, 1.0]
    target[:, 1] += 0.2 * target[:, 0] ** 2
    sp.write_mesh(tmp_path / "target.obj", sp.Mesh(target, cap.F))
    j = cli("project", DEMO / "demo_cap.obj", tmp_path / "target.obj", "--blend", 0.25, "-o", tmp_path / "p.obj",
            "--json")
    p = sp.project(cap.V, cap.F, target, blend=0.25)
    assert close(sp.read_mesh(tmp_path / "p.obj").V, p.V)
    for key in ("q_mean", "q_max", "q_mean_target", "distance", "eigenvalue"):
        assert close(getattr(p, key), j[key]), key
    assert close(p.rho.min(), j["rho_min"]) and close(p.rho.max(), j["rho_max"])

    j = cli("flow", DEMO / "demo_cap.obj", "--steps", 3, "--dt", 0.25, "--boundary", "keep", "-o", tmp_path / "fl",
            "--json")
    f = sp.flow(cap.V, cap.F, 3, 0.25, boundary="keep")
    assert close(f.willmore, j["willmore"]) and close(f.q_mean, j["q_mean"])
    for k in range(3):
        assert close(sp.read_mesh(tmp_path / f"fl_{k + 1:03d}.obj").V, f.V[k])

    j = cli("stats", DEMO / "demo_cap.obj", tmp_path / "p.obj", "--json")
    s = sp.stats(cap.V, cap.F, sp.read_mesh(tmp_path / "p.obj").V)
    for key, value in s.items():
        assert (value is None and j[key] is None) or close(value, j[key]), key


def test_info_and_repair_equal_the_cli(cli, tmp_path):
    from conftest import DATA
    for name in ("zero_area.obj", "flipped_part.obj", "bowtie.obj", "two_parts.obj"):
        j = cli("info", DATA / name, "--json")
        mesh = sp.read_mesh(DATA / name)
        for key in ("vertices", "faces", "edges", "boundary_loops", "genus", "components", "euler_characteristic",
                    "has_uv", "unused_vertices", "polygons", "solvable"):
            assert mesh.info[key] == j[key], (name, key)
        assert close(mesh.info["area"], j["area"])
        assert [(p["kind"], p["count"]) for p in mesh.problems] == [(p["kind"], p["count"]) for p in j["problems"]]
        assert [e["line"] for p in mesh.problems for e in p["examples"]] == \
            [e["line"] for p in j["problems"] for e in p["examples"]]
        j = cli("repair", DATA / name, "--weld", "-o", tmp_path / "r.obj", "--json")
        fixed = sp.repair(mesh, weld=True)
        for key, value in fixed.repair_report.items():
            if key not in ("problems_before", "problems_after"):
                assert value == j[key] or close(value, j[key]), (name, key)
        sp.write_mesh(tmp_path / "mine.obj", fixed)
        theirs, mine = sp.read_mesh(tmp_path / "r.obj"), sp.read_mesh(tmp_path / "mine.obj")
        assert np.array_equal(theirs.V, mine.V) and np.array_equal(theirs.F, mine.F), name
        assert (tmp_path / "r.obj").read_text().splitlines()[1:] == (tmp_path / "mine.obj").read_text().splitlines()[1:]
