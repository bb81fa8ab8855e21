"""Meshes as numpy arrays: reading, writing, repairing and generating them."""

import os

import numpy as np

from . import _core
from .errors import InputError

__all__ = ["Mesh", "read_mesh", "write_mesh", "repair", "mesh_info", "formats", "icosphere", "cube_sphere",
           "uv_sphere", "textured_sphere"]


class Mesh:
    """A triangle mesh as numpy arrays, as read from a file (``read_mesh``) or generated.

    Attributes:
        V: (n, 3) float64 positions, one row per vertex of the file (``v`` lines, in order; unused ones too).
        F: (m, 3) int64 triangles, 0-based rows of V, counter-clockwise seen from outside. Polygons of the file
            are split into triangles (ear clipping, as the solver splits them); ``face_polygon`` says which.
        UV: (k, 2) float64 texture coordinates (the file's ``vt``), or None when not every corner has one.
        FUV: (m, 3) int64 rows of UV for each triangle's corners, or None.
        face_polygon: (m,) int32 the file's polygon each triangle came from.
        face_material: (m,) int32 index into ``materials`` of each triangle (-1: none).
        materials: list of dicts ``{"name", "texture" (a path, or None), "color" ((r, g, b) of Kd)}``.
        problems: what stops the solve (empty when nothing does): a list of dicts ``{"kind", "title", "count",
            "examples": [{"text", "line", "vertices", "faces"}]}`` with 0-based rows of V and F
            (``spinpaint-cli info --json``'s ``problems``, with faces added). ``repair`` fixes them.
        warnings: what the reader noticed without failing (a missing material library or texture).
        info: the CLI's mesh keys (``vertices``, ``faces``, ``edges``, ``boundary_loops``, ``genus``,
            ``components``, ``euler_characteristic``, ``has_uv``), ``area``, ``unused_vertices``, ``polygons``,
            ``solvable``, as they were when the mesh was read.
        path: the file it was read from, or None.

    The arrays can be changed in place or replaced. ``write_mesh`` keeps the file's polygons, texture coordinates
    and materials as long as F (and FUV) still are the triangles it was read with; otherwise it writes the arrays'
    triangles.
    """

    def __init__(self, V, F, UV=None, FUV=None, *, face_polygon=None, face_material=None, materials=(),
                 problems=(), warnings=(), info=None, path=None, _source=None):
        """Mesh(V, F, UV=None, FUV=None): a mesh from arrays (F's dtype int32 or int64, converted to int64)."""
        self.V = np.asarray(V, dtype=np.float64)
        self.F = np.asarray(F)
        if self.F.dtype.kind in "iu":
            self.F = self.F.astype(np.int64, copy=False)
        self.UV = None if UV is None else np.asarray(UV, dtype=np.float64)
        self.FUV = None if FUV is None else np.asarray(FUV).astype(np.int64, copy=False)
        m = len(self.F)
        self.face_polygon = np.arange(m, dtype=np.int32) if face_polygon is None else face_polygon
        self.face_material = np.full(m, -1, dtype=np.int32) if face_material is None else face_material
        self.materials = list(materials)
        self.problems = list(problems)
        self.warnings = list(warnings)
        self.info = dict(info) if info is not None else None
        self.path = path
        self._source = _source

    @classmethod
    def _from_core(cls, d):
        return cls(d["V"], d["F"], d["UV"], d["FUV"], face_polygon=d["face_polygon"],
                   face_material=d["face_material"], materials=d["materials"], problems=d["problems"],
                   warnings=d["warnings"], info=d["info"], path=d["path"], _source=d["source"])

    @property
    def solvable(self):
        """Whether nothing stops the solve (``problems`` is empty)."""
        return not self.problems

    def copy(self):
        """A copy with its own arrays (it still writes with the file's polygons and materials)."""
        c = Mesh(self.V.copy(), self.F.copy(), None if self.UV is None else self.UV.copy(),
                 None if self.FUV is None else self.FUV.copy(), face_polygon=self.face_polygon.copy(),
                 face_material=self.face_material.copy(), materials=[dict(m) for m in self.materials],
                 problems=self.problems, warnings=self.warnings, info=self.info, path=self.path,
                 _source=self._source)
        return c

    def __repr__(self):
        where = f" from {self.path!r}" if self.path else ""
        uv = ", with UVs" if self.UV is not None else ""
        problems = f", {len(self.problems)} kinds of problems" if self.problems else ""
        return f"<spinpaint.Mesh{where}: {len(self.V)} vertices, {len(self.F)} triangles{uv}{problems}>"


# === Formats: the core reads every format it knows, telling it from the content (so a file named .obj that
# holds a PLY reads as the PLY); the writer is chosen by the output's extension.

def _read_any(path):
    return Mesh._from_core(_core.read_mesh(path))


def _write_any(path, mesh):
    _core.write_mesh(path, mesh.V, mesh.F, mesh.UV, mesh.FUV, mesh._source)


_FORMATS = {
    # name: (extensions, reader(path) -> Mesh, writer(path, mesh) or None when the format is only read)
    "obj": ((".obj",), _read_any, _write_any),
    "ply": ((".ply",), _read_any, _write_any),
    "stl": ((".stl",), _read_any, None),
    "off": ((".off",), _read_any, None),
    "gltf": ((".gltf", ".glb"), _read_any, None),
}
_WRITTEN = (".obj", ".ply", ".glb")


def formats():
    """The formats read: a dict of name -> tuple of file extensions (``write_mesh`` writes .obj, .ply, .glb)."""
    return {name: exts for name, (exts, _, _) in _FORMATS.items()}


def _writer_of(path):
    ext = os.path.splitext(os.fspath(path))[1].lower()
    if ext in _WRITTEN:
        return _write_any
    raise InputError(f"{os.fspath(path)}: writing {ext or 'files without an extension'} is not supported; "
                     f"spinpaint writes {', '.join(_WRITTEN)}")


def read_mesh(path):
    """Reads a mesh file into a ``Mesh``.

    Formats: OBJ (``v``/``vt``/``vn``/``f`` in every index form, polygons, ``mtllib``/``usemtl`` with ``map_Kd``
    and ``Kd``), PLY (ASCII and binary; UVs, a TextureFile comment), STL (ASCII and binary, welded by exact
    position), OFF and glTF 2.0 (.gltf, .glb: TEXCOORD_0, baseColorTexture, a material per primitive), told from
    the content, not the extension (docs/formats.md); ``formats()`` lists them. A mesh with problems that stop the
    solve is read all the same, its ``problems`` listed (``repair`` fixes them).

    Raises:
        InputError: the file cannot be read (not a regular file, too large, malformed, no faces, an index out of
            range, a NaN or huge coordinate), with the file, line and element; or its format is not read (the
            message lists those that are).
    """
    return _read_any(os.fspath(path))


def write_mesh(path, mesh, F=None, *, UV=None, FUV=None):
    """Writes a mesh: ``write_mesh(path, mesh)``, ``write_mesh(path, V, F)`` or ``write_mesh(path, (V, F))``.

    OBJ, PLY (binary little endian, positions as double) or glb (glTF binary, float positions, textures
    embedded), chosen by the extension; OBJ: numbers at full precision (the shortest text that reads back as the same
    double), vertex normals recomputed, written to a temporary file and renamed (never a partial file). A ``Mesh``
    read from a file keeps its polygons, texture coordinates and material library (named relative to the new
    file) while its F and FUV are still the ones it was read with; V (and UV) are its current values. From
    arrays: triangles, with UV and FUV when given.

    Raises:
        WriteError: the file cannot be written. ValueError: bad arrays.
    """
    path = os.fspath(path)
    if isinstance(mesh, Mesh):
        if F is not None or UV is not None or FUV is not None:
            raise TypeError("write_mesh(path, mesh) takes no F, UV or FUV: they are the mesh's")
    else:
        if F is None:
            if not (isinstance(mesh, (tuple, list)) and len(mesh) == 2):
                raise TypeError("write_mesh takes a Mesh, (V, F), or V and F")
            mesh, F = mesh
        mesh = Mesh(mesh, F, UV, FUV)
    _writer_of(path)(path, mesh)


def _arrays(mesh):
    if isinstance(mesh, Mesh):
        return mesh.V, mesh.F, mesh.UV, mesh.FUV, mesh._source
    if isinstance(mesh, (tuple, list)) and len(mesh) == 2:
        return mesh[0], mesh[1], None, None, None
    raise TypeError("expected a Mesh or (V, F)")


def repair(mesh, *, weld=False, weld_tolerance=None, largest_part=False, min_part_faces=0, area_threshold=1e-8):
    """The mesh repaired so that it can be solved, as ``spinpaint-cli repair`` does it: a new ``Mesh``.

    Steps, in order: weld vertices closer than ``weld_tolerance`` x the bounding box's diagonal (only with
    ``weld=True`` or a ``weld_tolerance``; default 1e-6); faces that repeat a vertex split or dropped, zero-area
    triangles dropped (area below ``area_threshold`` x the mean); faces beyond two on an edge dropped; each part
    oriented consistently; non-manifold vertices split; then only the largest part (``largest_part=True``) or
    none below ``min_part_faces`` triangles. The original vertices keep their rows; the file's polygons, texture
    coordinates and materials survive.

    Args:
        mesh: a ``Mesh`` (its current V) or ``(V, F)``.

    Returns:
        The repaired ``Mesh``; its ``repair_report`` attribute holds ``spinpaint-cli repair --json``'s keys
        (``welded_vertices``, ``flipped_faces``, ..., ``steps``, ``problems_before``, ``problems_after``,
        ``options``).

    Raises:
        InputError: nothing is left after the repair, or bad options.
    """
    V, F, UV, FUV, source = _arrays(mesh)
    d = _core.repair(V, F, UV, FUV, source, weld=weld, weld_tolerance=weld_tolerance, largest_part=largest_part,
                     min_part_faces=int(min_part_faces), area_threshold=float(area_threshold))
    out = Mesh._from_core(d)
    out.repair_report = d["report"]
    return out


def mesh_info(V, F):
    """What ``spinpaint-cli info --json`` says of a mesh of arrays: ``vertices`` (used ones), ``faces``,
    ``edges``, ``boundary_loops`` and ``genus`` (None while there are problems), ``components``,
    ``euler_characteristic``, ``has_uv``, ``part_genus`` (several parts), ``area``, ``unused_vertices``,
    ``problems`` (as ``Mesh.problems``) and ``solvable``."""
    return _core.mesh_info(V, F)


def icosphere(n):
    """The icosahedral unit sphere with every edge of the icosahedron split into ``n``: a ``Mesh`` of 10 n^2 + 2
    vertices and 20 n^2 triangles (``spinpaint-cli generate icosphere --resolution n``)."""
    return Mesh._from_core(_core.icosphere(int(n)))


def cube_sphere(n):
    """The unit cube sphere, an n x n grid of quads (two triangles each) per cube face projected to the sphere:
    a ``Mesh`` of 6 n^2 + 2 vertices and 12 n^2 triangles."""
    return Mesh._from_core(_core.cube_sphere(int(n)))


def uv_sphere(n_longitude=64, n_latitude=32):
    """A latitude-longitude unit sphere with texture coordinates (u = longitude / 2 pi, v = latitude from the
    south pole): a ``Mesh`` with UV and FUV."""
    return Mesh._from_core(_core.uv_sphere(int(n_longitude), int(n_latitude)))


def textured_sphere(n=32):
    """The demo's sphere: the cube sphere (n even) with conformal texture coordinates, each hemisphere mapped by
    stereographic projection onto a disc of the atlas (the demo, ``assets/demo/demo.obj``, is this sphere at
    n = 32 with a material)."""
    return Mesh._from_core(_core.textured_sphere(int(n)))
