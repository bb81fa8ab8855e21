"""SpinPaint from Python: spin transformations of triangle meshes (Crane, Pinkall & Schroeder, "Spin
Transformations of Discrete Surfaces", SIGGRAPH 2011) on numpy arrays.

Paint a change of curvature rho per face and get the conformal surface that has it::

    import numpy as np
    import spinpaint as sp

    mesh = sp.read_mesh("assets/demo/demo.obj")          # V (n, 3) float64, F (m, 3) int64, UV, FUV, ...
    rho = sp.rho_from_image(mesh, "assets/demo/demo_rho.png", scale=5)
    result = sp.apply(mesh.V, mesh.F, rho)               # one shot, as `spinpaint-cli apply`
    mesh.V = result.V
    sp.write_mesh("out.obj", mesh)                       # keeps the UVs and the material library

    solver = sp.Solver(mesh.V, mesh.F)                   # set up once ...
    for s in np.linspace(0, 5, 6):
        r = solver.solve(s * rho / 5)                    # ... and solve many times

Arrays: V float64 (n, 3); F int32 or int64 (m, 3), 0-based; per-face values float64 (m,). Bad arrays raise
ValueError naming the argument and the place; the core's failures raise the classes of ``spinpaint.errors``;
long computations release the GIL and stop on Ctrl+C. The documentation is docs/python.md.
"""

from . import errors
from ._core import __version__
from .errors import InputError, MeshError, SolveError, SpinPaintError, SpinPaintWarning, WriteError
from .mesh import (Mesh, cube_sphere, formats, icosphere, mesh_info, read_mesh, repair, textured_sphere, uv_sphere,
                   write_mesh)
from .solver import FlowResult, Result, Solver, apply, flow
from .tools import (ProjectionResult, Spectrum, bump_rho, displacement_from_image, filter_rho, mean_curvature,
                    project, quasi_conformal_error, rho_from_image, spectrum, stats, willmore_energy)

__all__ = [
    "__version__",
    # meshes
    "Mesh", "read_mesh", "write_mesh", "repair", "mesh_info", "formats", "icosphere", "cube_sphere", "uv_sphere",
    "textured_sphere",
    # the spin transformation
    "Solver", "Result", "apply", "flow", "FlowResult",
    # the other tools
    "rho_from_image", "displacement_from_image", "filter_rho", "bump_rho", "project", "ProjectionResult",
    "spectrum", "Spectrum", "mean_curvature", "willmore_energy", "quasi_conformal_error", "stats",
    # errors
    "errors", "SpinPaintError", "InputError", "MeshError", "SolveError", "WriteError", "SpinPaintWarning",
]
