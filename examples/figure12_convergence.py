#!/usr/bin/env python3
"""Figure 12's convergence table from Python (Sec. 6.3): a smooth bump on ever finer icospheres; the
quasi-conformal error Q_mean - 1 falls with the mean edge length h, and the fitted slope of log(Q_mean - 1)
against log h is the order of convergence. The same bump and spheres as `spinpaint-cli validate`'s
figure12_convergence.csv (docs/cli.md), so the numbers are the CLI's.

    PYTHONPATH=build/python /usr/bin/python3 examples/figure12_convergence.py [N ...]   (default 4 8 16 32 64)
"""

import sys
import warnings

import numpy as np

import spinpaint as sp

subdivisions = [int(a) for a in sys.argv[1:]] or [4, 8, 16, 32, 64]
warnings.simplefilter("ignore", sp.SpinPaintWarning)  # the coarsest sphere has faces with Q above 2: that is the point

print(f"{'subdivision':>11} {'faces':>7} {'mean edge':>10} {'Q_mean - 1':>12} {'Q_max':>9} {'seconds':>8}")
log_h, log_q = [], []
for n in subdivisions:
    mesh = sp.icosphere(n)
    V, F = mesh.V, mesh.F
    c = V[F].mean(axis=1)
    c /= np.linalg.norm(c, axis=1)[:, None]
    angle = np.arccos(np.minimum(1.0, c[:, 2]))
    rho = 4.0 * np.exp(-(angle / 0.6) ** 2)                  # validate's bump: 4 exp(-(angle / 0.6)^2)
    r = sp.apply(V, F, rho)
    edges = np.unique(np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1), axis=0)
    h = np.linalg.norm(V[edges[:, 0]] - V[edges[:, 1]], axis=1).mean()
    log_h.append(np.log(h))
    log_q.append(np.log(r.q_mean - 1))
    print(f"{n:>11} {len(F):>7} {h:>10.6f} {r.q_mean - 1:>12.6g} {r.q_max:>9.6f} {r.seconds['total']:>8.2f}")

if len(log_h) > 1:
    slope = np.polyfit(log_h, log_q, 1)[0]
    print(f"fitted slope of log(Q_mean - 1) against log(mean edge length): {slope:.3f}")
