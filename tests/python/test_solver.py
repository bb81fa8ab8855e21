"""The Solver: set up once, reused over many solves (as the editor does), boundaries, variants and placement."""

import time

import numpy as np
import pytest

import spinpaint as sp
from conftest import DEMO


def bump(mesh, center, amplitude=3.0, width=0.5):
    c = mesh.V[mesh.F].mean(axis=1)
    c /= np.linalg.norm(c, axis=1)[:, None]
    center = np.asarray(center, dtype=float) / np.linalg.norm(center)
    return amplitude * np.exp(-((np.arccos(np.clip(c @ center, -1, 1)) / width) ** 2))


@pytest.fixture(scope="module")
def sphere():
    return sp.icosphere(24)


def test_a_reused_solver_gives_a_fresh_solver_s_results(sphere):
    solver = sp.Solver(sphere.V, sphere.F)
    setup = solver.setup_seconds
    rhos = [bump(sphere, [np.cos(k), np.sin(k), 0.4], 2.0 + 0.2 * k) for k in range(4)]
    for rho in rhos:
        solver.solve(rho)
    for rho in rhos:
        warm = solver.solve(rho)  # from the last lambda: the same surface to the tolerance
        cold = solver.solve(rho, warm_start=False)  # from lambda = 1: the same solve as a fresh solver's
        fresh = sp.Solver(sphere.V, sphere.F).solve(rho)
        assert np.array_equal(cold.V, fresh.V) and cold.iterations == fresh.iterations
        assert np.abs(warm.V - fresh.V).max() < 1e-6 and abs(warm.q_mean - fresh.q_mean) < 1e-8
    assert solver.setup_seconds == setup  # set up once
    solver.reset_warm_start()
    assert np.array_equal(solver.solve(rhos[0]).V, sp.apply(sphere.V, sphere.F, rhos[0]).V)


def dabbed(mesh, k, amount=0.3):
    """Two smooth bumps and k brush dabs, each on the 2 % of the faces nearest a point a little further along (as
    tests/bench/bench_python.py paints)."""
    p = mesh.V[mesh.F].mean(axis=1)
    rho = 3.0 * np.exp(-np.sum((p - [0, 0, 1]) ** 2, axis=1) / 0.3) - 2.0 * np.exp(-np.sum((p - [1, 0, 0]) ** 2,
                                                                                            axis=1) / 0.2)
    for j in range(k):
        c = np.array([0.3 + 0.05 * j, 0.8, 0.5])
        near = np.argsort(np.sum((p - c / np.linalg.norm(c)) ** 2, axis=1))[: len(p) // 50]
        rho[near] += amount
    return rho


def test_ten_reused_solves_skip_the_set_up_and_cost_no_more_than_the_first():
    # As while painting: a dab before each solve. Solver() does the set-up (ordering, analysis, Laplacian) once;
    # every solve then assembles, factorises numerically and iterates, the first from lambda = 1 and the others
    # from the last lambda, so no later solve does more work than the first: no more iterations, and in time the
    # median of the nine below the set-up and first solve together (what apply pays each time). Timed on a
    # loaded machine, whose noise exceeds the solves' differences: up to three tries; the paired figures are in
    # docs/performance.md (tests/bench/bench_python.py).
    mesh = sp.cube_sphere(48)
    rhos = [dabbed(mesh, k) for k in range(10)]
    tries = []
    for _ in range(3):
        start = time.perf_counter()
        solver = sp.Solver(mesh.V, mesh.F)
        setup = time.perf_counter() - start
        times, iterations = [], []
        for k in range(10):
            start = time.perf_counter()
            r = solver.solve(rhos[k])
            times.append(time.perf_counter() - start)
            iterations.append(r.iterations)
            assert r.converged and "setup" not in r.seconds
        assert max(iterations[1:]) <= iterations[0] + 1, iterations
        tries.append((setup, times))
        if np.median(times[1:]) <= setup + times[0]:
            return
    pytest.fail(f"(set-up, solve times) of each try: {tries}")


def test_a_target_array_per_boundary_vertex_and_the_named_boundaries():
    cap = sp.read_mesh(DEMO / "demo_cap.obj")
    solver = sp.Solver(cap.V, cap.F)
    k = len(solver.boundary_vertices)
    assert k > 0 and len(set(solver.boundary_vertices)) == k and solver.boundary_vertices.max() < len(cap.V)
    T = solver.boundary_tangents()
    assert T.shape == (k, 3) and np.allclose(np.linalg.norm(T, axis=1), 1)
    assert solver.boundary_tangents("outgoing").shape == (k, 3)
    rho = bump(cap, [0.0, 1.0, 0.0], 2.0, 0.4)
    keep = solver.solve(rho, boundary="keep", warm_start=False)
    given = solver.solve(rho, boundary=3.0 * T, warm_start=False)  # the tangents themselves: kept, to tolerance
    assert np.abs(keep.V - given.V).max() < 1e-6
    turned = solver.solve(rho, boundary="rotate:20", warm_start=False)
    assert np.abs(turned.V - keep.V).max() > 1e-3
    with pytest.warns(sp.SpinPaintWarning, match="a compromise of weight 100 was used"):
        exact = solver.solve(rho, boundary="rotate:20", boundary_edges="exact", warm_start=False)
    assert exact.boundary_edge_weight is None or exact.boundary_edge_weight > 0
    bad = T.copy()
    bad[5] = 0
    with pytest.raises(ValueError, match=r"boundary\[5\] \(vertex \d+\) is zero"):
        solver.solve(rho, boundary=bad)
    with pytest.raises(sp.InputError, match="boundary conditions are implemented for the standard variant"):
        solver.solve(rho, boundary="keep", variant="generalized")
    with pytest.raises(sp.InputError):
        solver.solve(rho, boundary="file:/nonexistent/tangents.txt")
    assert solver.solve(rho, boundary="keep").converged  # still fine


def test_placement_variants_and_the_identity(sphere):
    rho = bump(sphere, [1, 0, 0], 2.0)
    unit = sp.apply(sphere.V, sphere.F, rho, place="unit")
    assert abs(np.linalg.norm(unit.V - unit.V.mean(axis=0), axis=1).max() - 1) < 1e-12
    original = sp.apply(sphere.V, sphere.F, rho)
    assert abs(sp.stats(sphere.V, sphere.F, original.V)["area_change"]) < 1e-9  # the input's units
    gen = sp.apply(sphere.V, sphere.F, rho, variant="generalized")
    assert gen.converged and gen.q_mean < 1.1
    zero = sp.apply(sphere.V, sphere.F, np.zeros(len(sphere.F)))
    assert zero.identity and np.array_equal(zero.V, sphere.V) and zero.seconds["setup"]["total"] == 0


def test_several_parts_and_unused_vertices():
    a, b = sp.icosphere(6), sp.icosphere(4)
    V = np.vstack([a.V, b.V + [3, 0, 0], [[9, 9, 9]]])  # the last row is used by no face
    F = np.vstack([a.F, b.F + len(a.V)])
    rho = np.concatenate([bump(a, [0, 0, 1]), np.zeros(len(b.F))])
    r = sp.Solver(V, F).solve(rho)
    assert len(r.parts) == 2 and r.parts[0]["faces"] == len(a.F)
    assert np.array_equal(r.V[-1], [9, 9, 9]) and np.array_equal(r.lam[-1], [1, 0, 0, 0])
    assert np.abs(r.V[len(a.V):-1] - V[len(a.V):-1]).max() < 1e-9  # rho = 0 there: that part stays
    assert sp.mesh_info(V, F)["unused_vertices"] == 1


def test_the_solve_s_failure_raises_solve_error_with_its_message(sphere):
    rho = bump(sphere, [0, 0, 1], 3.0)
    with pytest.raises(sp.SolveError) as e:
        sp.apply(sphere.V, sphere.F, rho, variant="generalized", max_iterations=1)
    assert e.value.code == "not_converged" and "solve failed" in str(e.value)
    assert isinstance(e.value, RuntimeError)
