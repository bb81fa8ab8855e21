#!/usr/bin/env python3
"""The Python module's Solver reused over ten solves, against its first solve and against sp.apply (which sets up
every time), on cube spheres (6 N^2 + 2 vertices) with the solver benchmark's two smooth bumps (paintedRho of
tests/bench/bench_solver.cpp) and a brush dab added before each solve (bench_solver's dab, a little further along
each time), as while painting.

Timings on a loaded machine move by 2-3x from one solve to the next, more than the solves differ, so the ten
solves are repeated in ROUNDS rounds, each with a fresh Solver, and every figure is the median over the rounds of
that solve's time (wall clock, and the process's CPU time), or its fastest round. The ratio of solve k's figure
to solve 1's is what "a reused Solver costs at most the first solve each time" is about; last, the same rho
solved by a fresh Solver and by a reused one, interleaved, compares the same work under the same load.

    PYTHONPATH=build/python /usr/bin/python3 tests/bench/bench_python.py [--smoke] [--rounds R] [N ...]
                                                            (default: 5 rounds, N = 48 and 96)

Prints a table per mesh and, last, one JSON line of every figure (docs/performance.md logs them). scripts/bench.sh
runs it after the Google Benchmark programs.
"""

import json
import statistics
import sys
import time

import numpy as np

import spinpaint as sp

SOLVES = 10


def painted_rho(mesh):
    p = mesh.V[mesh.F].mean(axis=1)
    return (3.0 * np.exp(-np.sum((p - [0, 0, 1]) ** 2, axis=1) / 0.3)
            - 2.0 * np.exp(-np.sum((p - [1, 0, 0]) ** 2, axis=1) / 0.2))


def dabbed(mesh, k, amount=0.3):
    """painted_rho with k brush dabs: each raises rho on the 2 % of the faces nearest to a point (bench_solver's
    dab), the next dab a little further along."""
    rho = painted_rho(mesh)
    p = mesh.V[mesh.F].mean(axis=1)
    for j in range(k):
        c = np.array([0.3 + 0.05 * j, 0.8, 0.5])
        c /= np.linalg.norm(c)
        near = np.argsort(np.sum((p - c) ** 2, axis=1))[: len(p) // 50]
        rho[near] += amount
    return rho


def timed(f):
    """(wall seconds, CPU seconds of the process's every thread, value)."""
    start, cpu = time.perf_counter(), time.process_time()
    value = f()
    return time.perf_counter() - start, time.process_time() - cpu, value


def run(n, rounds, solves):
    mesh = sp.cube_sphere(n)
    V, F = mesh.V, mesh.F
    rhos = [dabbed(mesh, k) for k in range(solves)]
    apply_wall, setup_wall, setup_cpu, iterations = [], [], [], []
    wall = [[] for _ in range(solves)]
    cpu = [[] for _ in range(solves)]
    for _ in range(rounds):
        t, _, r = timed(lambda: sp.apply(V, F, rhos[0]))
        apply_wall.append(t)
        t, c, solver = timed(lambda: sp.Solver(V, F))
        setup_wall.append(t)
        setup_cpu.append(c)
        its = []
        for k in range(solves):
            t, c, r = timed(lambda: solver.solve(rhos[k]))
            assert r.converged
            wall[k].append(t)
            cpu[k].append(c)
            its.append(r.iterations)
        iterations.append(its)
    # The same rho, the same work: a fresh Solver's first solve and a reused Solver's cold solve, interleaved.
    reused = sp.Solver(V, F)
    reused.solve(rhos[-1])
    pairs = []
    for _ in range(rounds):
        fresh = sp.Solver(V, F)
        first = timed(lambda: fresh.solve(rhos[-1], warm_start=False))[0]
        again = timed(lambda: reused.solve(rhos[-1], warm_start=False))[0]
        pairs.append((first, again))
    med = statistics.median
    row = {"N": n, "vertices": len(V), "faces": len(F), "rounds": rounds,
           "apply_s": med(apply_wall), "setup_s": med(setup_wall), "setup_cpu_s": med(setup_cpu),
           "solve_s": [med(w) for w in wall], "solve_cpu_s": [med(c) for c in cpu],
           "solve_min_s": [min(w) for w in wall], "iterations": iterations[0],
           "iterations_same_every_round": all(its == iterations[0] for its in iterations),
           "pairs_first_s": [p[0] for p in pairs], "pairs_reused_s": [p[1] for p in pairs],
           "pairs_median_first_s": med(p[0] for p in pairs), "pairs_median_reused_s": med(p[1] for p in pairs)}
    if solves > 1:
        for name in ("solve_s", "solve_cpu_s", "solve_min_s"):
            first, later = row[name][0], row[name][1:]
            row[name.replace("solve", "later_over_first")] = {"median": med(later) / first, "max": max(later) / first}
    return row


def main():
    args = sys.argv[1:]
    smoke = "--smoke" in args
    rounds = 1 if smoke else 5
    if "--rounds" in args:
        rounds = int(args[args.index("--rounds") + 1])
        del args[args.index("--rounds"):args.index("--rounds") + 2]
    sizes = [int(a) for a in args if a != "--smoke"] or ([16] if smoke else [48, 96])
    solves = 3 if smoke else SOLVES
    rows = []
    for n in sizes:
        row = run(n, rounds, solves)
        rows.append(row)
        print(f"cube sphere N = {n}: {row['vertices']} vertices, {row['faces']} faces, medians of {rounds} rounds")
        print(f"  sp.apply (set-up + solve) {row['apply_s']:.3f} s; Solver() {row['setup_s']:.3f} s "
              f"({row['setup_cpu_s']:.3f} s CPU)")
        print(f"  solve k      {' '.join(f'{k + 1:>6}' for k in range(solves))}")
        print(f"  wall s       {' '.join(f'{t:6.3f}' for t in row['solve_s'])}")
        print(f"  CPU s        {' '.join(f'{t:6.3f}' for t in row['solve_cpu_s'])}")
        print(f"  fastest s    {' '.join(f'{t:6.3f}' for t in row['solve_min_s'])}")
        print(f"  iterations   {' '.join(f'{i:>6}' for i in row['iterations'])}"
              f"{'' if row['iterations_same_every_round'] else ' (round 1; others differ)'}")
        if solves > 1:
            w, c, f = row["later_over_first_s"], row["later_over_first_cpu_s"], row["later_over_first_min_s"]
            print(f"  solves 2-{solves} against solve 1: median {w['median']:.2f}x, largest {w['max']:.2f}x "
                  f"(CPU: {c['median']:.2f}x, {c['max']:.2f}x; fastest: {f['median']:.2f}x, {f['max']:.2f}x)")
        print(f"  the same rho, interleaved {rounds} times: a fresh Solver's first solve "
              f"{row['pairs_median_first_s']:.3f} s, a reused Solver's cold solve {row['pairs_median_reused_s']:.3f} s "
              "(medians)")
    print(json.dumps({"bench": "python_solver_reuse", "rows": rows}))


if __name__ == "__main__":
    main()
