// Meshes in and out: reading and writing OBJ, the repair, a mesh's description, and the generated spheres.
// A mesh read from a file travels as arrays plus a `_Source` handle holding the file's model (polygons, texture
// coordinates, materials), so a mesh written back keeps them as the CLI's outputs do.

#include "common.h"

#include <cmath>
#include <optional>

namespace spin::python {

namespace {

// The model a mesh came from, and its triangles as the mesh's arrays give them, to tell whether arrays handed
// back still describe that model.
struct Source {
  std::shared_ptr<const ObjModel> model;
  Eigen::MatrixX3i F;   // triangles, indices into the model's positions
  Eigen::MatrixX3i FUV; // their corners' texture coordinates (empty without)
};

py::object jsonLoads(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

// The arrays and the rest of a Mesh (spinpaint/mesh.py) for a model and its mesh.
py::dict meshDict(const std::shared_ptr<const ObjModel>& model, const TriMesh& mesh) {
  const int nF = mesh.nFaces();
  Source source;
  source.model = model;
  source.F.resize(nF, 3);
  for (int t = 0; t < nF; ++t)
    for (int j = 0; j < 3; ++j) source.F(t, j) = mesh.vertexToObj[mesh.F(t, j)];
  std::vector<int> facePolygon(mesh.faceToPolygon), faceMaterial(nF, -1);
  for (int t = 0; t < nF; ++t) {
    const int p = mesh.faceToPolygon[t];
    if (p >= 0 && p < static_cast<int>(model->polyMaterial.size())) faceMaterial[t] = model->polyMaterial[p];
  }
  py::object UV = py::none(), FUV = py::none();
  if (mesh.hasUV) {
    // A triangle's corners are corners of its polygon: the first corner of that polygon at the same vertex.
    source.FUV.resize(nF, 3);
    for (int t = 0; t < nF; ++t) {
      const int p = mesh.faceToPolygon[t];
      for (int j = 0; j < 3; ++j) {
        int corner = model->polyStart[p];
        for (int c = model->polyStart[p]; c < model->polyStart[p + 1]; ++c)
          if (model->cornerV[c] == source.F(t, j)) {
            corner = c;
            break;
          }
        source.FUV(t, j) = model->cornerVT[corner];
      }
    }
    Eigen::MatrixXd uv(model->texcoords.size(), 2);
    for (size_t i = 0; i < model->texcoords.size(); ++i) uv.row(i) = model->texcoords[i].transpose();
    UV = toArray(uv);
    FUV = toIndexArray(source.FUV);
  }
  Eigen::MatrixXd V(model->positions.size(), 3);
  for (size_t i = 0; i < model->positions.size(); ++i) V.row(i) = model->positions[i].transpose();

  py::list materials;
  for (size_t i = 0; i < model->materialNames.size(); ++i) {
    py::dict d;
    d["name"] = model->materialNames[i];
    const std::string texture = i < model->diffuseTextures.size() ? model->diffuseTextures[i] : "";
    d["texture"] = texture.empty() ? py::object(py::none()) : py::object(py::str(texture));
    const Eigen::Vector3d kd = i < model->diffuseColors.size() ? model->diffuseColors[i] : Eigen::Vector3d::Zero();
    d["color"] = py::make_tuple(kd.x(), kd.y(), kd.z());
    materials.append(d);
  }
  py::dict info = jsonLoads(meshSummaryJson(mesh));
  info["area"] = totalArea(mesh.V, mesh.F);
  info["unused_vertices"] = static_cast<int>(model->positions.size()) - mesh.nVertices();
  info["polygons"] = model->nPolygons();
  info["solvable"] = mesh.solvable();

  py::dict d;
  d["V"] = toArray(V);
  d["F"] = toIndexArray(source.F);
  d["UV"] = UV;
  d["FUV"] = FUV;
  d["face_polygon"] = toIntVector(facePolygon);
  d["face_material"] = toIntVector(faceMaterial);
  d["materials"] = materials;
  d["problems"] = problemsList(mesh.problems);
  d["warnings"] = model->warnings;
  d["info"] = info;
  d["path"] = model->sourcePath.empty() ? py::object(py::none()) : py::object(py::str(model->sourcePath));
  d["source"] = py::cast(std::move(source));
  return d;
}

py::dict meshDict(ObjModel&& model) {
  auto shared = std::make_shared<const ObjModel>(std::move(model));
  const std::shared_ptr<TriMesh> mesh = meshFromModel(*shared, false);
  return meshDict(shared, *mesh);
}

} // namespace

// The source's polygons, texture coordinates and materials with V's positions (and UV's values) when F (and FUV)
// are the source's triangles; else triangles made of the arrays alone.
ObjModel modelOf(const py::handle& Vobj, const py::handle& Fobj, const py::handle& UVobj, const py::handle& FUVobj,
                 const py::handle& sourceObj) {
  const Eigen::MatrixX3d V = positionsArg(Vobj, "V");
  const Eigen::MatrixX3i F = facesArg(Fobj, "F", V.rows());
  std::optional<Eigen::MatrixX2d> UV;
  std::optional<Eigen::MatrixX3i> FUV;
  if (!UVobj.is_none()) UV = uvArg(UVobj, "UV");
  if (!FUVobj.is_none()) {
    if (!UV) throw py::value_error("FUV is given without UV");
    FUV = facesArg(FUVobj, "FUV", UV->rows(), "UV");
    if (FUV->rows() != F.rows())
      throw py::value_error("FUV must have one row per face of F (" + std::to_string(F.rows()) + "), not " +
                            std::to_string(FUV->rows()));
  } else if (UV) {
    throw py::value_error("UV is given without FUV (the texture coordinates of each face's corners)");
  }
  if (!sourceObj.is_none()) {
    const Source& source = sourceObj.cast<const Source&>();
    const ObjModel& m = *source.model;
    const bool sameFaces =
        F.rows() == source.F.rows() && F == source.F && V.rows() == static_cast<Eigen::Index>(m.positions.size());
    const bool sameCorners = FUV ? source.FUV.rows() == FUV->rows() && *FUV == source.FUV &&
                                       UV->rows() == static_cast<Eigen::Index>(m.texcoords.size())
                                 : source.FUV.rows() == 0;
    if (sameFaces && sameCorners) {
      ObjModel model = m;
      for (Eigen::Index i = 0; i < V.rows(); ++i) model.positions[i] = V.row(i).transpose();
      if (UV)
        for (Eigen::Index i = 0; i < UV->rows(); ++i) model.texcoords[i] = UV->row(i).transpose();
      return model;
    }
  }
  ObjModel model = modelFromArrays(V, F);
  if (UV) {
    for (Eigen::Index i = 0; i < UV->rows(); ++i) model.texcoords.push_back(UV->row(i).transpose());
    for (Eigen::Index t = 0; t < F.rows(); ++t)
      for (int j = 0; j < 3; ++j) model.cornerVT[3 * t + j] = (*FUV)(t, j);
  }
  return model;
}

namespace {

py::dict readMeshFile(const std::string& path) {
  ObjModel model;
  Status s;
  {
    py::gil_scoped_release release;
    s = readMesh(path, model);
  }
  if (!s.ok()) raiseStatus(s);
  return meshDict(std::move(model));
}

void writeMeshFile(const std::string& path, const py::handle& V, const py::handle& F, const py::handle& UV,
                   const py::handle& FUV, const py::handle& source) {
  const ObjModel model = modelOf(V, F, UV, FUV, source);
  Status s;
  {
    py::gil_scoped_release release;
    s = writeMesh(path, model, model.positions);
  }
  if (!s.ok()) raiseStatus(s);
}

py::dict repairArrays(const py::handle& V, const py::handle& F, const py::handle& UV, const py::handle& FUV,
                      const py::handle& source, bool weld, std::optional<double> weldTolerance, bool largestPart,
                      int minPartFaces, double areaThreshold) {
  RepairOptions o; // every step, as `spinpaint-cli repair`
  o.weld = weld;
  o.keepLargestPart = largestPart;
  if (weldTolerance) {
    if (!(*weldTolerance > 0 && *weldTolerance < 1))
      throw py::value_error("weld_tolerance is a fraction of the bounding box's diagonal in (0, 1)");
    o.weldTolerance = *weldTolerance;
    o.weld = true;
  }
  if (minPartFaces < 0) throw py::value_error("min_part_faces is a whole number of triangles (>= 0)");
  o.minPartFaces = minPartFaces;
  if (!(areaThreshold >= 0 && areaThreshold < 1))
    throw py::value_error("area_threshold is a fraction of the mean triangle area in [0, 1)");
  o.areaThreshold = areaThreshold;

  const ObjModel model = modelOf(V, F, UV, FUV, source);
  const std::shared_ptr<TriMesh> before = meshFromModel(model, false);
  ObjModel fixed;
  RepairReport r;
  Status s;
  {
    py::gil_scoped_release release;
    s = repairModel(model, o, fixed, r);
  }
  if (!s.ok()) raiseStatus(s);
  py::dict d = meshDict(std::move(fixed));
  py::dict report;
  report["welded_vertices"] = r.weldedVertices;
  report["dropped_repeated_vertex_faces"] = r.droppedRepeatedFaces;
  report["split_self_touching_faces"] = r.splitRepeatedFaces;
  report["dropped_zero_area_triangles"] = r.droppedZeroAreaTriangles;
  report["dropped_non_manifold_edge_faces"] = r.droppedNonManifoldFaces;
  report["flipped_faces"] = r.flippedFaces;
  report["non_orientable_parts"] = r.nonOrientableParts;
  report["dropped_non_orientable_faces"] = r.droppedNonOrientableFaces;
  report["split_vertices"] = r.splitVertices;
  report["dropped_parts"] = r.droppedParts;
  report["dropped_part_faces"] = r.droppedPartFaces;
  report["parts_before"] = r.partsBefore;
  report["parts_after"] = r.partsAfter;
  report["faces_before"] = r.facesBefore;
  report["faces_after"] = r.facesAfter;
  report["steps"] = r.lines();
  report["problems_before"] = problemsList(before->problems);
  report["problems_after"] = d["problems"];
  py::dict options;
  options["weld"] = o.weld;
  options["weld_tolerance"] = o.weldTolerance;
  options["area_threshold"] = o.areaThreshold;
  options["largest_part"] = o.keepLargestPart;
  options["min_part_faces"] = o.minPartFaces;
  report["options"] = options;
  d["report"] = report;
  return d;
}

py::dict meshInfo(const py::handle& Vobj, const py::handle& Fobj) {
  const Eigen::MatrixX3d V = positionsArg(Vobj, "V");
  const Eigen::MatrixX3i F = facesArg(Fobj, "F", V.rows());
  const std::shared_ptr<TriMesh> mesh = meshFromArrays(V, F, false);
  py::dict info = jsonLoads(meshSummaryJson(*mesh));
  info["area"] = totalArea(mesh->V, mesh->F);
  info["unused_vertices"] = static_cast<int>(V.rows()) - mesh->nVertices();
  info["problems"] = problemsList(mesh->problems);
  info["solvable"] = mesh->solvable();
  return info;
}

void checkResolution(int n, int lo, int hi, const char* name) {
  if (n < lo || n > hi)
    throw py::value_error(std::string(name) + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                          "], not " + std::to_string(n));
}

} // namespace

void bindMesh(py::module_& m) {
  py::class_<Source>(m, "_Source",
                     "The model a Mesh was read or generated from (its polygons, texture coordinates and materials), "
                     "kept so that write_mesh and repair keep them.")
      .def_property_readonly(
          "path", [](const Source& s) { return s.model->sourcePath; }, "The file it was read from ('' if generated).")
      .def_property_readonly(
          "polygons", [](const Source& s) { return s.model->nPolygons(); }, "Its number of polygons.");

  m.def("read_mesh", &readMeshFile, py::arg("path"),
        "read_mesh(path) -> dict: a mesh file's mesh (OBJ, PLY, STL, OFF, glTF; the format told from the content) "
        "as the arrays of spinpaint.Mesh (V, F, UV, FUV, face_polygon, "
        "face_material), its materials, problems, warnings, info and _Source. Raises InputError naming the file, "
        "line and element when it cannot be read.");
  m.def("write_mesh", &writeMeshFile, py::arg("path"), py::arg("V"), py::arg("F"), py::arg("UV") = py::none(),
        py::arg("FUV") = py::none(), py::arg("source") = py::none(),
        "write_mesh(path, V, F, UV=None, FUV=None, source=None): writes an OBJ, PLY or glb (as the extension says) "
        "atomically (full precision but glb's float positions); with "
        "the _Source of the arrays' mesh and the same F (and FUV), its polygons, UVs and materials are kept.");
  m.def("repair", &repairArrays, py::arg("V"), py::arg("F"), py::arg("UV") = py::none(), py::arg("FUV") = py::none(),
        py::arg("source") = py::none(), py::arg("weld") = false, py::arg("weld_tolerance") = py::none(),
        py::arg("largest_part") = false, py::arg("min_part_faces") = 0, py::arg("area_threshold") = 1e-8,
        "repair(V, F, UV, FUV, source, weld, weld_tolerance, largest_part, min_part_faces, area_threshold) -> dict: "
        "the repaired mesh's dict (as read_mesh's) with 'report' (spinpaint-cli repair --json's keys).");
  m.def("mesh_info", &meshInfo, py::arg("V"), py::arg("F"),
        "mesh_info(V, F) -> dict: the CLI's mesh keys (vertices, faces, edges, boundary_loops, genus, components, "
        "euler_characteristic, has_uv), area, unused_vertices, problems, solvable.");
  m.def(
      "icosphere",
      [](int n) {
        checkResolution(n, 1, 1000, "n");
        Eigen::MatrixX3d V;
        Eigen::MatrixX3i F;
        icosahedralSphere(n, V, F);
        return meshDict(modelFromArrays(V, F));
      },
      py::arg("n"), "icosphere(n) -> dict: the icosahedral unit sphere, every edge split into n (20 n^2 faces).");
  m.def(
      "cube_sphere",
      [](int n) {
        checkResolution(n, 1, 1000, "n");
        Eigen::MatrixX3d V;
        Eigen::MatrixX3i F;
        cubeSphere(n, V, F);
        return meshDict(modelFromArrays(V, F));
      },
      py::arg("n"), "cube_sphere(n) -> dict: the unit cube sphere, an n x n grid per cube face (12 n^2 faces).");
  m.def(
      "uv_sphere",
      [](int nLongitude, int nLatitude) {
        checkResolution(nLongitude, 3, 10000, "n_longitude");
        checkResolution(nLatitude, 2, 10000, "n_latitude");
        if (static_cast<long long>(nLongitude) * nLatitude > 20000000)
          throw py::value_error("n_longitude * n_latitude must be at most 2e7");
        return meshDict(uvSphere(nLongitude, nLatitude));
      },
      py::arg("n_longitude"), py::arg("n_latitude"),
      "uv_sphere(n_longitude, n_latitude) -> dict: a latitude-longitude unit sphere with texture coordinates.");
  m.def(
      "textured_sphere",
      [](int n) {
        checkResolution(n, 2, 1000, "n");
        if (n % 2) throw py::value_error("n must be even (the equator is an edge loop), not " + std::to_string(n));
        return meshDict(texturedSphere(n));
      },
      py::arg("n"),
      "textured_sphere(n) -> dict: the demo's cube sphere with conformal (stereographic) texture coordinates.");
}

} // namespace spin::python
