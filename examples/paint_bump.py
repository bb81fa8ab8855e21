#!/usr/bin/env python3
"""A bump painted from numpy and written out.

rho is painted straight onto the demo sphere's faces with numpy (a raised bump and a lowered ring around it),
solved, and the deformed mesh is written with the demo's texture coordinates and material, so its graticule
shows how little the map shears (Q_mean close to 1).

    PYTHONPATH=build/python /usr/bin/python3 examples/paint_bump.py [OUT.obj]   (default out/paint_bump.obj)
"""

import os
import sys

import numpy as np

import spinpaint as sp

HERE = os.path.dirname(os.path.abspath(__file__))
out = sys.argv[1] if len(sys.argv) > 1 else os.path.join("out", "paint_bump.obj")

mesh = sp.read_mesh(os.path.join(HERE, "..", "assets", "demo", "demo.obj"))
centres = mesh.V[mesh.F].mean(axis=1)                        # (m, 3) the faces' centroids
angle = np.arccos(np.clip(centres @ [0.0, 0.6, 0.8] / np.linalg.norm(centres, axis=1), -1, 1))
rho = 4.0 * np.exp(-(angle / 0.35) ** 2) - 1.5 * np.exp(-((angle - 0.8) / 0.15) ** 2)   # bump and ring

result = sp.apply(mesh.V, mesh.F, rho)
print(f"{len(mesh.F)} faces, rho in [{rho.min():.3f}, {rho.max():.3f}]: eigenvalue {result.eigenvalue:.6g}, "
      f"{result.iterations} solves, Q_mean {result.q_mean:.5f}, Q_max {result.q_max:.5f}, "
      f"{result.seconds['total']:.2f} s")

os.makedirs(os.path.dirname(out) or ".", exist_ok=True)
mesh.V = result.V                                            # same faces: the UVs and the material are kept
sp.write_mesh(out, mesh)
print(f"wrote {out}")
