"""The paper's other tools on arrays: rho from images, rho filters and conformal bumps, projection, the Dirac
spectrum, mean curvature, the quasi-conformal error and the comparison of two immersions."""

import os

from . import _core
from .mesh import Mesh

__all__ = ["rho_from_image", "displacement_from_image", "filter_rho", "bump_rho", "project", "ProjectionResult",
           "spectrum", "Spectrum", "mean_curvature", "willmore_energy", "quasi_conformal_error", "stats"]


def _textured(mesh):
    if not isinstance(mesh, Mesh):
        raise TypeError("expected a Mesh (with UV and FUV)")
    return mesh.V, mesh.F, mesh.UV, mesh.FUV, mesh._source


def rho_from_image(mesh, path, scale=5.0):
    """rho per face from a grayscale image through the mesh's texture coordinates, as ``spinpaint-cli apply
    --rho-image IMG --scale S``: each face gets the mean of three bilinear samples at its corners' UVs, and gray
    g in [0, 1] gives rho = (2 g - 1) * scale (SpinXForm's mapping; default scale 5).

    Args:
        mesh: a ``Mesh`` with UV and FUV. path: any image stb_image reads (PNG, JPEG, ...; 8 or 16 bits; colour
            is converted to luminance). scale: S.

    Returns:
        (m,) float64, one value per row of ``mesh.F``.

    Raises:
        InputError: no texture coordinates, or an image that cannot be read.
    """
    V, F, UV, FUV, source = _textured(mesh)
    return _core.rho_from_image(V, F, UV, FUV, source, os.fspath(path), float(scale))


def displacement_from_image(mesh, path, amplitude=0.1):
    """A displacement per vertex from a grayscale image through the UVs, g = amplitude * gray (the corner samples
    of a vertex averaged), as ``spinpaint-cli filter --displacement-image``: the input of ``bump_rho``.

    Returns:
        (n,) float64, one value per row of ``mesh.V`` (0 for unused rows).
    """
    V, F, UV, FUV, source = _textured(mesh)
    return _core.displacement_from_image(V, F, UV, FUV, source, os.fspath(path), float(amplitude))


def filter_rho(V, F, rho, *, lowpass=None, highpass=None, unsharp=None, gain=1.0, invert=False, clamp=None):
    """Filters rho over the surface, not in a flat image (Sec. 7.1, Figure 13), as ``spinpaint-cli filter``.

    At most one filter, then the gain, then the clamp:

    - ``lowpass=T``: heat diffusion for time T (in units of area), (M_F + T L_F) rho_T = M_F rho: keeps the
      area-weighted mean, smooths features smaller than about sqrt(T);
    - ``highpass=T``: rho - lowpass(T), the detail;
    - ``unsharp=(amount, T)``: rho + amount (rho - lowpass(T)), sharpened;
    - ``gain=G`` multiplies (``invert=True``: by -G); ``clamp=(lo, hi)`` clamps.

    Args:
        V, F: the mesh. rho: (m,) float64 per face.

    Returns:
        (m,) float64.

    Raises:
        MeshError: problems that stop the solve. SolveError: a result that is not finite (named by its step), or
        a time so long that the areas are lost in rounding beside it.
    """
    return _core.filter_rho(V, F, rho, lowpass=lowpass, highpass=highpass,
                            unsharp=None if unsharp is None else tuple(map(float, unsharp)), gain=float(gain),
                            invert=bool(invert), clamp=None if clamp is None else tuple(map(float, clamp)))


def bump_rho(V, F, g):
    """The rho of a conformal bump (Sec. 7.1, Figure 20): the spin transformation whose surface is like the
    normal offset f + g N, without its shear. Per face the mean of its corners' (1/2) (L g)_i / M_i.

    Args:
        V, F: the mesh. g: (n,) float64 the offset per vertex (row of V).

    Returns:
        (m,) float64 rho per face, for ``apply`` or ``Solver.solve``.
    """
    return _core.bump_rho(V, F, g)


class ProjectionResult:
    """The result of ``project``.

    Attributes:
        V: (n, 3) the spin transformation nearest to the target, placed onto it by the best similarity.
        rho: (m,) the fitted change of curvature.
        q_mean, q_max: its quasi-conformal error against the original (1 is ideal).
        q_mean_target: the target's own Q_mean (how far the deformation was from conformal).
        distance: the rms vertex distance to the target over the target's radius.
        eigenvalue, residual, iterations, converged: the solve's.
    """

    __slots__ = ("V", "rho", "q_mean", "q_max", "q_mean_target", "distance", "eigenvalue", "residual", "iterations",
                 "converged")

    def __init__(self, d):
        """ProjectionResult(d): from the dict of spinpaint._core."""
        for k in self.__slots__:
            setattr(self, k, d[k])

    def __repr__(self):
        return (f"<spinpaint.ProjectionResult: Q_mean {self.q_mean:.5f} (the target {self.q_mean_target:.5f}), "
                f"distance {self.distance:.4g}>")


def project(V, F, V_target, blend=0.0, *, variant="standard", tolerance=1e-10, max_iterations=100):
    """The spin transformation nearest to an arbitrary deformation V -> V_target of the same mesh (Sec. 7.2,
    Figures 4, 14, 21, 22), as ``spinpaint-cli project``: per face the best-fit similarity, the rho that best
    explains them, the solve, and the result placed onto the target.

    Args:
        V, F: the original. V_target: (n, 3) the deformed positions (same rows).
        blend: in [0, 1]: 0 the spin transformation (conformal), 1 the least-squares reconstruction from the
            similarities (closer to the target, not conformal).
        variant, tolerance, max_iterations: as for ``Solver.solve``.

    Returns:
        A ``ProjectionResult``.
    """
    return ProjectionResult(_core.project(V, F, V_target, blend=float(blend), variant=variant,
                                          tolerance=float(tolerance), max_iterations=int(max_iterations)))


class Spectrum:
    """The result of ``spectrum``.

    Attributes:
        eigenvalues: (K,) the quaternionic eigenvalues, ascending by |gamma| (the constants' 0 first); each
            stands for 4 real ones.
        residuals: (K,) |D*D l - gamma B*D l| / (|gamma| |B*D l|).
        solves: linear solves with the factor of D*D. seconds: the run's time.
        vectors: (K, n, 4) the eigenvectors (w, x, y, z per vertex), or None unless asked for.
        spheres: (K - 1, n, 3) the Dirac spheres (each eigenvector but the first, minus its mean, as a spin
            transformation, unit placement; Figure 9), or None unless asked for.
    """

    __slots__ = ("eigenvalues", "residuals", "solves", "seconds", "vectors", "spheres")

    def __init__(self, d):
        """Spectrum(d): from the dict of spinpaint._core."""
        for k in self.__slots__:
            setattr(self, k, d.get(k))

    def __repr__(self):
        return f"<spinpaint.Spectrum: {len(self.eigenvalues)} eigenvalues in {self.seconds:.2f} s>"


def spectrum(V, F, count=20, *, tolerance=1e-6, vectors=False, spheres=False):
    """The ``count`` quaternionic eigenvalues of smallest |gamma| of the Dirac operator, D*D l = gamma B*D l
    (Eq. 6 with rho = 0; Sec. 6.2, Figures 8 and 9), as ``spinpaint-cli spectrum``. Needs a closed mesh. Ctrl+C
    stops it.

    Args:
        V, F: the mesh. count: K. tolerance: the eigen residual to reach.
        vectors: also return the eigenvectors. spheres: also return the Dirac spheres.

    Returns:
        A ``Spectrum``.
    """
    return Spectrum(_core.spectrum(V, F, count=int(count), tolerance=float(tolerance), vectors=bool(vectors),
                                   spheres=bool(spheres)))


def mean_curvature(V, F, *, per_face=False):
    """The signed mean curvature H, from the mean-curvature normal H N = -(1/2) Delta f (cotan Laplacian):
    positive on a sphere with outward normals, 0 at boundary vertices.

    Returns:
        (n,) float64 per vertex (row of V; 0 for unused rows), or with ``per_face=True`` (m,) per face (the mean
        of its interior corners'), the H of ``flow``'s rho(t) = -t H.
    """
    return _core.mean_curvature(V, F, per_face=bool(per_face))


def willmore_energy(V, F):
    """The Willmore energy W = sum over interior vertices of H_i^2 M_i (the integral of H^2; 4 pi on a round
    sphere)."""
    return _core.willmore_energy(V, F)


def quasi_conformal_error(V, F, V2):
    """The quasi-conformal error per face (Sec. 6.1): sigma_max / sigma_min of the affine map taking each triangle
    of V to the same triangle of V2. 1 is ideal (conformal); a face that collapses gets inf.

    Returns:
        (m,) float64.
    """
    return _core.quasi_conformal_error(V, F, V2)


def stats(V, F, V2):
    """Compares two immersions of the same mesh, as ``spinpaint-cli stats --json``: ``q_mean`` (area-weighted by
    V's areas), ``q_max``, ``area_original``, ``area_deformed``, ``area_change``, ``volume_original``,
    ``volume_deformed``, ``volume_change`` (None for a mesh with boundary)."""
    return _core.stats(V, F, V2)
