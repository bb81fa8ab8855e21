#!/usr/bin/env python3
"""A folder of meshes processed in batch, with a progress line.

Every OBJ in IN_FOLDER is read, repaired when it has problems that stop the solve, and smoothed by the conformal
Willmore flow's closed form at time T (rho = -T H, Sec. 7.3; the kept boundary on open meshes), then written to
OUT_FOLDER under the same name, its UVs and materials kept. One Solver per mesh; a mesh that fails is reported
and the batch goes on; Ctrl+C stops it cleanly between or inside solves.

    PYTHONPATH=build/python /usr/bin/python3 examples/batch.py IN_FOLDER OUT_FOLDER [T]   (default T 0.5)
"""

import os
import sys
import time
import warnings

import spinpaint as sp

if len(sys.argv) < 3:
    sys.exit(__doc__)
src, dst = sys.argv[1], sys.argv[2]
t = float(sys.argv[3]) if len(sys.argv) > 3 else 0.5
names = sorted(n for n in os.listdir(src) if n.lower().endswith(".obj"))
os.makedirs(dst, exist_ok=True)
warnings.simplefilter("ignore", sp.SpinPaintWarning)          # the summary says what matters

done, failed, start = 0, [], time.perf_counter()
for i, name in enumerate(names, 1):
    print(f"\r[{i}/{len(names)}] {name[:40]:<40}", end="", flush=True)
    try:
        mesh = sp.read_mesh(os.path.join(src, name))
        if not mesh.solvable:
            mesh = sp.repair(mesh, weld=True)
        solver = sp.Solver(mesh.V, mesh.F)
        boundary = "keep" if mesh.info["boundary_loops"] else "free"
        r = solver.solve(-t * sp.mean_curvature(mesh.V, mesh.F, per_face=True), boundary=boundary)
        mesh.V = r.V
        sp.write_mesh(os.path.join(dst, name), mesh)
        done += 1
        print(f"\r[{i}/{len(names)}] {name[:40]:<40} {len(mesh.F):>8} faces  Q_mean {r.q_mean:.4f}  "
              f"{r.seconds['total']:.2f} s", end="", flush=True)
    except sp.SpinPaintError as e:
        failed.append((name, str(e)))
print(f"\n{done} of {len(names)} meshes written to {dst} in {time.perf_counter() - start:.1f} s")
for name, why in failed:
    print(f"  {name}: {why}")
sys.exit(1 if failed else 0)
