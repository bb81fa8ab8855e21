"""The examples/ scripts run and do what they say."""

import os
import re
import shutil
import subprocess
import sys

import numpy as np

import spinpaint as sp
from conftest import DATA, DEMO, SOURCE

EXAMPLES = SOURCE / "examples"


def run(script, *args, ok=True):
    p = subprocess.run([sys.executable, str(EXAMPLES / script), *map(str, args)], capture_output=True, text=True,
                       env=dict(os.environ))
    assert (p.returncode == 0) == ok, f"{script}: exit {p.returncode}\n{p.stdout}\n{p.stderr}"
    return p.stdout


def test_paint_bump_writes_the_deformed_demo(tmp_path):
    out = run("paint_bump.py", tmp_path / "bump.obj")
    assert "Q_mean 1.0" in out
    mesh, demo = sp.read_mesh(tmp_path / "bump.obj"), sp.read_mesh(DEMO / "demo.obj")
    assert np.array_equal(mesh.F, demo.F) and np.array_equal(mesh.UV, demo.UV) and mesh.materials
    assert np.abs(mesh.V - demo.V).max() > 0.05


def test_figure12_prints_the_table_and_the_slope():
    out = run("figure12_convergence.py", 4, 8, 16)
    rows = [line.split() for line in out.splitlines() if re.match(r"\s+\d+\s+\d+", line)]
    assert [int(r[1]) for r in rows] == [320, 1280, 5120]
    q = [float(r[3]) for r in rows]
    assert q[0] > q[1] > q[2] > 0
    slope = float(re.search(r"fitted slope .*: ([\d.]+)", out).group(1))
    assert slope >= 0.9  # as the core's test of Figure 12 asserts (docs/testing.md)


def test_batch_processes_a_folder_and_reports_what_failed(tmp_path):
    src, dst = tmp_path / "in", tmp_path / "out"
    src.mkdir()
    shutil.copy(DEMO / "demo_cap.obj", src / "cap.obj")
    shutil.copy(DATA / "zero_area.obj", src / "needs_repair.obj")
    sp.write_mesh(src / "sphere.obj", sp.icosphere(6))
    (src / "broken.obj").write_text("v 0 0 0\nf 1 2 3\n")
    out = run("batch.py", src, dst, 0.5, ok=False)
    assert "[4/4]" in out and "3 of 4 meshes written" in out and "broken.obj:" in out
    assert sorted(os.listdir(dst)) == ["cap.obj", "needs_repair.obj", "sphere.obj"]
    assert sp.read_mesh(dst / "cap.obj").F.shape == sp.read_mesh(src / "cap.obj").F.shape
