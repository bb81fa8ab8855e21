"""The paper's other tools: filters, bumps, projection, the spectrum, curvature, the flow, the conformal error."""

import numpy as np
import pytest

import spinpaint as sp
from conftest import DEMO


@pytest.fixture(scope="module")
def demo():
    return sp.read_mesh(DEMO / "demo.obj")


def test_rho_from_an_image_and_a_displacement(demo):
    rho = sp.rho_from_image(demo, DEMO / "demo_rho.png", 5)
    assert rho.shape == (len(demo.F),) and -5 <= rho.min() < 0 < rho.max() <= 5
    assert np.allclose(sp.rho_from_image(demo, DEMO / "demo_rho.png", 2), rho * 2 / 5)
    g = sp.displacement_from_image(demo, DEMO / "demo_rho.png", 0.1)
    assert g.shape == (len(demo.V),) and 0 <= g.min() and g.max() <= 0.1
    with pytest.raises(sp.InputError, match="no texture coordinates"):
        sp.rho_from_image(sp.icosphere(3), DEMO / "demo_rho.png")
    with pytest.raises(sp.InputError):
        sp.rho_from_image(demo, DEMO / "missing.png")


def test_filters_keep_the_mean_and_smooth(demo):
    rho = sp.rho_from_image(demo, DEMO / "demo_rho.png", 5)
    info = sp.stats(demo.V, demo.F, demo.V)
    area = sp.quasi_conformal_error(demo.V, demo.F, demo.V)
    assert np.allclose(area, 1) and info["q_mean"] == pytest.approx(1)
    low = sp.filter_rho(demo.V, demo.F, rho, lowpass=0.01)
    high = sp.filter_rho(demo.V, demo.F, rho, highpass=0.01)
    assert np.allclose(low + high, rho)
    assert np.ptp(low) < np.ptp(rho)
    sharp = sp.filter_rho(demo.V, demo.F, rho, unsharp=(1.0, 0.01), gain=2, invert=True, clamp=(-3, 3))
    assert sharp.min() >= -3 and sharp.max() <= 3
    with pytest.raises(sp.SolveError, match="not finite"):
        sp.filter_rho(demo.V, demo.F, rho, gain=1e308)


def test_a_conformal_bump_rises_where_it_is_painted():
    sphere = sp.icosphere(16)
    g = 0.1 * np.exp(-np.sum((sphere.V - [0, 0, 1]) ** 2, axis=1) / 0.1)
    r = sp.apply(sphere.V, sphere.F, sp.bump_rho(sphere.V, sphere.F, g))
    top = np.argmax(sphere.V[:, 2])
    assert r.V[top, 2] - r.V[:, 2].mean() > sphere.V[top, 2] - sphere.V[:, 2].mean()
    assert r.q_mean < 1.05


def test_projection_of_a_similarity_is_conformal():
    sphere = sp.icosphere(10)
    c, s = np.cos(0.3), np.sin(0.3)
    R = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    target = 1.7 * sphere.V @ R.T + [1, 2, 3]
    p = sp.project(sphere.V, sphere.F, target)
    assert p.q_mean == pytest.approx(1, abs=1e-6) and p.distance < 1e-6
    stretched = sphere.V * [1.5, 1, 1]
    q = sp.project(sphere.V, sphere.F, stretched, blend=0.5)
    assert q.q_mean_target > q.q_mean > 1 and 0 < q.distance < 0.2 and q.rho.shape == (len(sphere.F),)
    with pytest.raises(ValueError, match="blend"):
        sp.project(sphere.V, sphere.F, stretched, blend=2)


def test_the_sphere_s_dirac_spectrum_is_near_the_integers():
    sphere = sp.icosphere(12)
    s = sp.spectrum(sphere.V, sphere.F, 8, vectors=True, spheres=True)
    assert s.eigenvalues[0] == 0 and np.abs(np.abs(s.eigenvalues[1:]) - np.round(np.abs(s.eigenvalues[1:]))).max() < 0.1
    assert s.vectors.shape == (8, len(sphere.V), 4) and s.spheres.shape == (7, len(sphere.V), 3)
    cap = sp.read_mesh(DEMO / "demo_cap.obj")
    with pytest.raises(sp.SpinPaintError):
        sp.spectrum(cap.V, cap.F, 4)


def test_mean_curvature_willmore_and_the_flow():
    sphere = sp.icosphere(16)
    H = sp.mean_curvature(sphere.V, sphere.F)
    assert np.median(H) == pytest.approx(1, abs=0.01) and np.allclose(H, 1, atol=0.2)  # valence 5: 1.15
    assert sp.willmore_energy(sphere.V, sphere.F) == pytest.approx(4 * np.pi, rel=0.01)
    cap = sp.read_mesh(DEMO / "demo_cap.obj")
    f = sp.flow(cap.V, cap.F, 4, 0.25, boundary="keep")
    assert f.V.shape == (4, len(cap.V), 3) and np.allclose(f.t, [0.25, 0.5, 0.75, 1.0])
    assert f.willmore[-1] < f.willmore[0] and len(f.q_mean) == 4
    boundary = sp.Solver(cap.V, cap.F).boundary_vertices
    assert np.all(sp.mean_curvature(cap.V, cap.F)[boundary] == 0)
