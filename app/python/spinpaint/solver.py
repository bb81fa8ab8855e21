"""The spin transformation: ``Solver`` (set up once, solve many times), ``apply`` (one shot) and ``flow``."""

import warnings as _warnings

from . import _core
from .errors import SpinPaintWarning
from .mesh import Mesh

__all__ = ["Solver", "Result", "FlowResult", "apply", "flow"]

_OPTIONS_DOC = """
        rho: (m,) float64, the change of mean-curvature half-density per face (row of F).
        variant: ``"standard"`` (Eq. 7, the default), ``"generalized"`` (Eq. 6) or ``"spinxform"`` (SpinXForm
            v0.1's three inverse iterations).
        boundary: for meshes with boundary: ``"free"`` (the natural boundary, the default), ``"keep"`` (the
            tangents keep their direction), ``"rotate:DEGREES"`` (every tangent turned about the normal),
            ``"flatten"`` (each loop's tangents projected onto its best-fit plane, Figure 17), ``"file:PATH"`` (a
            tangent file, docs/formats.md), ``"mesh:PATH"`` (the tangents of another shape of the same mesh), or a
            (k, 3) array of target tangents, one per boundary vertex in the order of ``Solver.boundary_vertices``
            (normalised; a zero row is an error).
        boundary_edges: ``"soft"`` (default), ``"exact"`` or ``"weighted:K"`` (K > 0): how the new boundary's
            edges follow their targets (docs/method.md, "Boundary conditions").
        boundary_tangent: ``"central"`` (default) or ``"outgoing"`` (the paper's): what the tangent T of a
            boundary vertex is.
        tolerance: the relative eigen residual to stop at (default 1e-10).
        max_iterations: the cap on linear solves with the factor (default 100).
        place: ``"original"`` (the input's frame and units, the default) or ``"unit"`` (SpinXForm's: centred,
            largest vertex norm 1).
"""


class Result:
    """The result of a solve (``Solver.solve``, ``apply``).

    Attributes:
        V: (n, 3) float64 the new positions, one per row of the input V (unused rows keep theirs).
        eigenvalue: gamma, the eigenvalue of the similarity field lambda.
        residual: the relative residual of the eigen equation, |E l - gamma l| / (|gamma| |l|).
        residual_floor: the smallest residual double precision can show here; below max(tolerance, floor) counts
            as converged.
        converged: whether the eigen solve converged.
        iterations: linear solves with the factor.
        q_mean, q_max: the quasi-conformal error (1 is ideal), area-weighted mean and largest.
        q: (m,) float64 the quasi-conformal error per face.
        lam: (n, 4) float64 the similarity field lambda (w, x, y, z per vertex; unused rows 1, 0, 0, 0), or None.
        poisson_residual, integrability_residual, shift: as ``spinpaint-cli apply --json``'s keys.
        boundary_edge_weight: the weight the boundary edges got (None: exact, 0: none).
        parts: for a mesh of several parts, a dict per part (faces, rigid, q_mean, q_max, eigenvalue, converged).
        identity: True when nothing had to be solved (rho = 0, or a constant on a closed surface with the
            standard variant): V is the input, bit for bit (docs/method.md, "Nothing to do, nothing done").
        warnings: what the CLI would print as warnings (each also issued as a ``SpinPaintWarning``).
        seconds: a dict of stages in seconds: ``update`` ({total, assembly, factorization, iterations, poisson,
            quality}), ``total`` (the call's wall clock) and, for ``apply``, ``setup`` ({total, pattern, ordering,
            ordering_cached, analysis, laplacian}).
    """

    __slots__ = ("V", "lam", "eigenvalue", "residual", "residual_floor", "iterations", "converged", "shift",
                 "poisson_residual", "integrability_residual", "q_mean", "q_max", "q", "boundary_edge_weight",
                 "parts", "identity", "warnings", "seconds")

    def __init__(self, d):
        """Result(d): from the dict of spinpaint._core (not made by hand)."""
        for k in self.__slots__:
            setattr(self, k, d[k])

    def __repr__(self):
        state = "identity" if self.identity else ("converged" if self.converged else "not converged")
        return (f"<spinpaint.Result: {len(self.V)} vertices, eigenvalue {self.eigenvalue:.10g}, residual "
                f"{self.residual:.3g} after {self.iterations} solves ({state}), Q_mean {self.q_mean:.6f}, "
                f"Q_max {self.q_max:.6f}, {self.seconds['total']:.3f} s>")


def _warn(messages, stacklevel=3):
    for m in messages:
        _warnings.warn(m, SpinPaintWarning, stacklevel=stacklevel)


def _vf(V, F):
    if isinstance(V, Mesh) and F is None:
        return V.V, V.F
    if F is None:
        raise TypeError("expected V and F (or a Mesh)")
    return V, F


class Solver:
    """The spin transformation of one mesh, set up once and solved for as many rho as you like.

    ``Solver(V, F)`` does the per-mesh set-up at once: the cotan Laplacian and its factor, the vertex graph's
    fill-reducing ordering, E's sparsity pattern and its symbolic analysis (per part for a mesh of several).
    Every ``solve`` then only assembles, factorises numerically and iterates, warm-started from the last lambda,
    as the editor does while you paint. The set-up and every solve release the GIL and stop on Ctrl+C
    (``KeyboardInterrupt`` within about 0.5 s; the solver stays usable). A Solver serves one thread at a time.

    Args:
        V: (n, 3) float64 positions (any real dtype is converted; unused rows are allowed and kept), or a Mesh.
        F: (m, 3) int32 or int64 triangles, 0-based rows of V.
        ordering_cache: a folder (or ``"default"``: ``$XDG_CACHE_HOME/spinpaint/orderings``) where the vertex
            graph's ordering is kept between runs for the same connectivity (``apply --ordering-cache``).

    Raises:
        ValueError: bad arrays (shape, dtype, NaN, an index out of range), naming the argument and the place.
        MeshError: the mesh has problems that stop the solve (``.problems`` lists them; ``repair`` fixes them).
        SolveError: the set-up failed (e.g. the factor would not fit in memory).

    Example::

        import numpy as np, spinpaint as sp
        mesh = sp.icosphere(16)
        solver = sp.Solver(mesh.V, mesh.F)
        for s in (1, 2, 3):
            rho = s * np.sin(5 * mesh.V[mesh.F].mean(axis=1)[:, 2])
            print(solver.solve(rho).q_mean)
    """

    def __init__(self, V, F=None, *, ordering_cache=None):
        V, F = _vf(V, F)
        self._solver = _core._Solver(V, F, None if ordering_cache is None else str(ordering_cache))
        _warn(self._solver.warnings, 2)

    def solve(self, rho, variant="standard", boundary="free", tolerance=1e-10, place="original", *,
              boundary_edges="soft", boundary_tangent="central", max_iterations=100, warm_start=True):
        d = self._solver.solve(rho, variant=variant, boundary=boundary, boundary_edges=boundary_edges,
                               boundary_tangent=boundary_tangent, tolerance=tolerance, max_iterations=max_iterations,
                               place=place, warm_start=warm_start)
        result = Result(d)
        _warn(result.warnings)
        return result

    solve.__doc__ = """Solves the eigenproblem for lambda and the Poisson problem for the new surface.

    Args:""" + _OPTIONS_DOC + \
        """        warm_start: start from the last solve's lambda (default True; False: from lambda = 1, as a fresh
            Solver, which is what ``spinpaint-cli apply`` does).

    Returns:
        A ``Result``.

    Raises:
        ValueError: bad rho (shape, NaN) or options. InputError: a boundary file that cannot be read, a boundary
        condition with another variant than the standard one. SolveError: the solve failed (its message says
        why). KeyboardInterrupt: Ctrl+C (the solver stays usable).
    """

    @property
    def boundary_vertices(self):
        """(k,) int32 the boundary's vertices (rows of V), loop after loop in loop order: the rows of a boundary
        target array."""
        return self._solver.boundary_vertices

    def boundary_tangents(self, kind="central"):
        """(k, 3) float64 the unit tangents T at ``boundary_vertices`` (``"central"``: the difference of the
        neighbours along the loop; ``"outgoing"``: the boundary edge leaving the vertex). ``boundary=`` these
        keeps the tangents, as ``boundary="keep"`` does (to the solve's tolerance)."""
        return self._solver.boundary_tangents(kind)

    @property
    def setup_seconds(self):
        """The set-up's stages in seconds: ``total``, ``pattern``, ``ordering``, ``ordering_cached``,
        ``analysis``, ``laplacian``, and ``wall`` (the whole constructor, the mesh's checks included)."""
        return self._solver.setup_seconds

    @property
    def info(self):
        """The CLI's mesh keys: vertices, faces, edges, boundary_loops, genus, components, euler_characteristic,
        has_uv (and part_genus for several parts)."""
        return self._solver.info

    def reset_warm_start(self):
        """Forgets the last lambda: the next solve starts from lambda = 1, as a fresh Solver's first."""
        self._solver.reset_warm_start()

    def __repr__(self):
        return f"<spinpaint.Solver: {self._solver.vertices} vertices, {self._solver.faces} triangles>"


def apply(V, F, rho, variant="standard", boundary="free", tolerance=1e-10, place="original", *,
          boundary_edges="soft", boundary_tangent="central", max_iterations=100, ordering_cache=None):
    d = _core.apply(V, F, rho, variant=variant, boundary=boundary, boundary_edges=boundary_edges,
                    boundary_tangent=boundary_tangent, tolerance=tolerance, max_iterations=max_iterations,
                    place=place, ordering_cache=None if ordering_cache is None else str(ordering_cache))
    result = Result(d)
    _warn(result.warnings)
    return result


apply.__doc__ = """The spin transformation in one call: ``Solver(V, F).solve(rho, ...)``, as
    ``spinpaint-cli apply`` does it (the same numbers, to rounding). When nothing is asked for (rho = 0 with the
    free or kept boundary, or a constant rho on a closed surface with the standard variant) the input comes back
    bit for bit without a set-up. For many rho on one mesh, a ``Solver`` saves the set-up each time.

    Args:
        V: (n, 3) float64 positions. F: (m, 3) int32 or int64 triangles.""" + _OPTIONS_DOC + \
    """        ordering_cache: as for ``Solver``.

    Returns:
        A ``Result`` whose ``seconds`` also has the set-up's stages.

    Raises:
        As ``Solver`` and ``Solver.solve``.
    """


class FlowResult:
    """The steps of the conformal Willmore flow (``flow``).

    Attributes:
        V: (steps, n, 3) float64 the surface at t = dt, 2 dt, ... (rows as the input's).
        t: (steps,) the times.
        willmore: (steps + 1,) the Willmore energy (integral of H^2) of the input, then of each step.
        q_mean: (steps,) each step's Q_mean.
        seconds: the whole flow's wall clock.
    """

    __slots__ = ("V", "t", "willmore", "q_mean", "seconds")

    def __init__(self, d):
        """FlowResult(d): from the dict of spinpaint._core."""
        for k in self.__slots__:
            setattr(self, k, d[k])

    def __repr__(self):
        return (f"<spinpaint.FlowResult: {len(self.t)} steps to t = {self.t[-1]:.4g}, Willmore energy "
                f"{self.willmore[0]:.6g} -> {self.willmore[-1]:.6g}>")


def flow(V, F, steps, dt, boundary="free", tolerance=1e-10):
    """The conformal Willmore flow in its closed form on a disk, rho(t) = -t H with H the input's mean curvature
    (Sec. 7.3, Figures 16 top and 17), as ``spinpaint-cli flow``: one solve per step with one set-up, warm-started.
    t = 1 removes the mean curvature.

    Args:
        V, F: the mesh. steps: the number of steps (1 to 100,000). dt: the step in t (> 0).
        boundary: as for ``Solver.solve`` (``"flatten"`` keeps the rim in a plane while the surface flattens).
        tolerance: as for ``Solver.solve``.

    Returns:
        A ``FlowResult``. Raises as ``Solver``; Ctrl+C stops it (``KeyboardInterrupt``).
    """
    return FlowResult(_core.flow(V, F, int(steps), float(dt), boundary=boundary, tolerance=tolerance))
