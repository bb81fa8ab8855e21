// The paper's other tools from Python, each as the CLI's command does it: rho from images, rho filters and
// conformal bumps (filter), projection (project), the Dirac spectrum (spectrum), mean curvature and the Willmore
// energy (flow), the quasi-conformal error and the comparison of two immersions (stats).

#include "common.h"

#include <cmath>
#include <cstdio>
#include <optional>
#include <utility>

namespace spin::python {

namespace {

std::string shortNumber(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", x);
  return text;
}

struct Arrays {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  std::shared_ptr<TriMesh> mesh;
};
Arrays solvableArrays(const py::handle& Vobj, const py::handle& Fobj) {
  Arrays a;
  a.V = positionsArg(Vobj, "V");
  a.F = facesArg(Fobj, "F", a.V.rows());
  a.mesh = meshFromArrays(a.V, a.F, true);
  return a;
}

GrayImage loadImage(const std::string& path) {
  GrayImage image;
  Status s;
  {
    py::gil_scoped_release release;
    s = loadGrayImage(path, image);
  }
  if (!s.ok()) raiseStatus(s);
  return image;
}

std::shared_ptr<TriMesh> texturedMesh(const py::handle& V, const py::handle& F, const py::handle& UV,
                                      const py::handle& FUV, const py::handle& source) {
  if (UV.is_none() || FUV.is_none())
    raiseStatus(Status::invalid("the mesh has no texture coordinates (UV and FUV), so an image cannot be mapped "
                                "onto it: give rho per face as an array instead"));
  return meshFromModel(modelOf(V, F, UV, FUV, source), false);
}

py::array_t<double> rhoFromImageFile(const py::handle& V, const py::handle& F, const py::handle& UV,
                                     const py::handle& FUV, const py::handle& source, const std::string& path,
                                     double scale) {
  if (!std::isfinite(scale)) throw py::value_error("scale must be a finite number");
  const std::shared_ptr<TriMesh> mesh = texturedMesh(V, F, UV, FUV, source);
  const GrayImage image = loadImage(path);
  Eigen::VectorXd rho;
  const Status s = rhoFromImage(*mesh, image, scale, rho);
  if (!s.ok()) raiseStatus(s);
  return toVector(rho);
}

py::array_t<double> displacementFromImageFile(const py::handle& V, const py::handle& F, const py::handle& UV,
                                              const py::handle& FUV, const py::handle& source, const std::string& path,
                                              double amplitude) {
  if (!std::isfinite(amplitude)) throw py::value_error("amplitude must be a finite number");
  const std::shared_ptr<TriMesh> mesh = texturedMesh(V, F, UV, FUV, source);
  const GrayImage image = loadImage(path);
  const Eigen::VectorXd g = displacementFromImage(*mesh, image, amplitude);
  const auto rows = static_cast<Eigen::Index>(mesh->objToVertex.size()); // the rows of V
  return toVector(fieldToInputRows(*mesh, rows, g, Eigen::RowVectorXd::Zero(1)).col(0));
}

// `spinpaint-cli filter`'s steps after the source: the filter, then gain (negated by invert), then the clamp;
// a result that is not finite is an error naming the step.
py::array_t<double> filterRho(const py::handle& Vobj, const py::handle& Fobj, const py::handle& rhoObj,
                              std::optional<double> lowpass, std::optional<double> highpass,
                              std::optional<std::pair<double, double>> unsharp, double gain, bool invert,
                              std::optional<std::pair<double, double>> clamp) {
  if (lowpass.has_value() + highpass.has_value() + unsharp.has_value() > 1)
    throw py::value_error("give at most one of lowpass, highpass, unsharp");
  double t = 0, amount = 0;
  if (lowpass || highpass) {
    t = lowpass ? *lowpass : *highpass;
    if (!(t >= 0) || !std::isfinite(t))
      throw py::value_error(std::string(lowpass ? "lowpass" : "highpass") + " needs a time >= 0");
  }
  if (unsharp) {
    amount = unsharp->first, t = unsharp->second;
    if (!(t >= 0) || !std::isfinite(t) || !std::isfinite(amount))
      throw py::value_error("unsharp needs (amount, time) with a finite amount and a time >= 0");
  }
  if (!std::isfinite(gain)) throw py::value_error("gain must be a finite number");
  double lo = -HUGE_VAL, hi = HUGE_VAL;
  if (clamp) {
    lo = clamp->first, hi = clamp->second;
    if (!(lo <= hi)) throw py::value_error("clamp needs (min, max) with min <= max");
  }
  const Arrays a = solvableArrays(Vobj, Fobj);
  const Eigen::VectorXd rho = valuesArg(rhoObj, "rho", a.mesh->nFaces(), "face");
  Eigen::VectorXd out = rho;
  Status s;
  runWithoutGil([&] {
    RhoFilter filter(*a.mesh);
    if (lowpass) s = filter.lowPass(rho, t, out);
    if (highpass) s = filter.highPass(rho, t, out);
    if (unsharp) s = filter.unsharpMask(rho, amount, t, out);
  });
  if (!s.ok()) raiseStatus(s);
  const auto overflowed = [&](const std::string& what) {
    raiseStatus(Status::fail(StatusCode::InternalError,
                             what + " gives values that are not finite (rho of the input in [" +
                                 shortNumber(rho.minCoeff()) + ", " + shortNumber(rho.maxCoeff()) + "])"));
  };
  const char* name = lowpass ? "lowpass" : highpass ? "highpass" : unsharp ? "unsharp" : nullptr;
  if (name && !out.allFinite()) overflowed(std::string("the filter ") + name);
  out *= invert ? -gain : gain;
  if (!out.allFinite()) overflowed("gain " + shortNumber(gain) + (name ? " after the filter" : ""));
  out = out.cwiseMax(lo).cwiseMin(hi);
  return toVector(out);
}

py::array_t<double> bumpRho(const py::handle& Vobj, const py::handle& Fobj, const py::handle& gObj) {
  const Arrays a = solvableArrays(Vobj, Fobj);
  const Eigen::VectorXd g = valuesArg(gObj, "g", a.V.rows(), "vertex (row of V)");
  return toVector(rhoFromDisplacement(*a.mesh, toMeshRows(*a.mesh, g).col(0)));
}

py::dict project(const py::handle& Vobj, const py::handle& Fobj, const py::handle& targetObj, double blend,
                 const std::string& variant, double tolerance, int maxIterations) {
  if (!(blend >= 0 && blend <= 1)) throw py::value_error("blend must be in [0, 1]");
  SpinOptions options;
  if (!parseVariant(variant, options.variant)) throw py::value_error(unknownVariantMessage(variant));
  if (!(tolerance > 0) || !std::isfinite(tolerance)) throw py::value_error("tolerance must be a positive number");
  if (maxIterations < 1) throw py::value_error("max_iterations must be a positive integer");
  options.tolerance = tolerance;
  options.maxIterations = maxIterations;
  const Arrays a = solvableArrays(Vobj, Fobj);
  const Eigen::MatrixX3d target = positionsArg(targetObj, "V_target");
  if (target.rows() != a.V.rows())
    throw py::value_error("V_target must have the rows of V (" + std::to_string(a.V.rows()) + "), not " +
                          std::to_string(target.rows()));
  const std::shared_ptr<TriMesh> deformed = meshFromArrays(target, a.F, true); // as the CLI reads DEFORMED.obj
  ProjectionResult p;
  double qTarget = 1;
  runWithoutGil([&] {
    p = projectDeformation(a.mesh, deformed->V, blend, options);
    qTarget =
        quasiConformalStats(quasiConformalError(a.mesh->V, deformed->V, a.mesh->F), faceAreas(a.mesh->V, a.mesh->F))
            .mean;
  });
  if (!p.status.ok()) raiseStatus(p.status, "projection failed: ");
  py::dict d;
  d["V"] = toArray(toInputRows(*a.mesh, a.V, p.positions));
  d["rho"] = toVector(p.rho);
  d["q_mean"] = p.qMean;
  d["q_max"] = p.qMax;
  d["q_mean_target"] = qTarget;
  d["distance"] = p.distance;
  d["eigenvalue"] = p.spin.eigenvalue;
  d["residual"] = p.spin.eigenResidual;
  d["iterations"] = p.spin.iterations;
  d["converged"] = p.spin.converged;
  return d;
}

py::dict spectrum(const py::handle& Vobj, const py::handle& Fobj, int count, double tolerance, bool vectors,
                  bool spheres) {
  if (count < 1 || count > 100000) throw py::value_error("count must be a positive integer");
  if (!(tolerance > 0) || !std::isfinite(tolerance)) throw py::value_error("tolerance must be a positive number");
  const Arrays a = solvableArrays(Vobj, Fobj);
  DiracSpectrum spec;
  std::vector<SpinResult> sphereResults;
  Status failed;
  runInterruptible([&](const CancelToken& cancel) {
    spec = diracSpectrum(*a.mesh, count, tolerance, cancel);
    if (!spec.status.ok() || !spheres) return;
    // The Dirac spheres (Figure 9): each eigenvector but the constants' as a spin transformation, unit placement.
    SpinSolver solver(a.mesh, cancel);
    if (!solver.setupStatus().ok()) return void(failed = solver.setupStatus());
    SpinOptions o;
    o.placement = Placement::Unit;
    for (size_t k = 1; k < spec.vectors.size() && !cancel.cancelled(); ++k) {
      Eigen::MatrixX4d lambda = spec.vectors[k];
      lambda.rowwise() -= lambda.colwise().mean();
      sphereResults.push_back(solver.reconstruct(lambda, o));
      if (!sphereResults.back().status.ok()) return void(failed = sphereResults.back().status);
    }
  });
  if (!spec.status.ok()) raiseStatus(spec.status);
  if (!failed.ok()) raiseStatus(failed);
  const int K = static_cast<int>(spec.eigenvalues.size());
  py::dict d;
  d["eigenvalues"] = toVector(Eigen::Map<const Eigen::VectorXd>(spec.eigenvalues.data(), K));
  d["residuals"] = toVector(Eigen::Map<const Eigen::VectorXd>(spec.residuals.data(), spec.residuals.size()));
  d["solves"] = spec.solves;
  d["seconds"] = spec.seconds;
  const auto rows = static_cast<py::ssize_t>(a.V.rows());
  if (vectors) {
    py::array_t<double> X({static_cast<py::ssize_t>(spec.vectors.size()), rows, py::ssize_t(4)});
    auto w = X.mutable_unchecked<3>();
    const Eigen::RowVectorXd zero = Eigen::RowVectorXd::Zero(4);
    for (size_t k = 0; k < spec.vectors.size(); ++k) {
      const Eigen::MatrixXd Q = fieldToInputRows(*a.mesh, rows, spec.vectors[k], zero);
      for (py::ssize_t i = 0; i < rows; ++i)
        for (int j = 0; j < 4; ++j) w(k, i, j) = Q(i, j);
    }
    d["vectors"] = X;
  }
  if (spheres) {
    py::array_t<double> X({static_cast<py::ssize_t>(sphereResults.size()), rows, py::ssize_t(3)});
    auto w = X.mutable_unchecked<3>();
    for (size_t k = 0; k < sphereResults.size(); ++k) {
      const Eigen::MatrixX3d P = toInputRows(*a.mesh, a.V, sphereResults[k].positions);
      for (py::ssize_t i = 0; i < rows; ++i)
        for (int j = 0; j < 3; ++j) w(k, i, j) = P(i, j);
    }
    d["spheres"] = X;
  }
  return d;
}

py::array_t<double> meanCurvatureOf(const py::handle& Vobj, const py::handle& Fobj, bool perFace) {
  const Arrays a = solvableArrays(Vobj, Fobj);
  if (perFace) return toVector(meanCurvaturePerFace(*a.mesh, a.mesh->V));
  const Eigen::VectorXd H = meanCurvature(*a.mesh, a.mesh->V);
  return toVector(fieldToInputRows(*a.mesh, a.V.rows(), H, Eigen::RowVectorXd::Zero(1)).col(0));
}

double willmoreOf(const py::handle& Vobj, const py::handle& Fobj) {
  const Arrays a = solvableArrays(Vobj, Fobj);
  return willmoreEnergy(*a.mesh, a.mesh->V);
}

std::pair<Eigen::MatrixX3d, Eigen::MatrixX3i> twoImmersions(const py::handle& Vobj, const py::handle& Fobj,
                                                            const py::handle& V2obj, Eigen::MatrixX3d& V2) {
  Eigen::MatrixX3d V = positionsArg(Vobj, "V");
  Eigen::MatrixX3i F = facesArg(Fobj, "F", V.rows());
  V2 = positionsArg(V2obj, "V2");
  if (V2.rows() != V.rows())
    throw py::value_error("V2 must have the rows of V (" + std::to_string(V.rows()) + "), not " +
                          std::to_string(V2.rows()));
  return {std::move(V), std::move(F)};
}

py::array_t<double> qcError(const py::handle& Vobj, const py::handle& Fobj, const py::handle& V2obj) {
  Eigen::MatrixX3d V2;
  const auto [V, F] = twoImmersions(Vobj, Fobj, V2obj, V2);
  return toVector(quasiConformalError(V, V2, F));
}

// `spinpaint-cli stats`: the meshes read as apply reads them (problems refused), then the comparison.
py::dict stats(const py::handle& Vobj, const py::handle& Fobj, const py::handle& V2obj) {
  Eigen::MatrixX3d V2;
  const auto [V, F] = twoImmersions(Vobj, Fobj, V2obj, V2);
  const std::shared_ptr<TriMesh> a = meshFromArrays(V, F, true), b = meshFromArrays(V2, F, true);
  const QuasiConformalStats q = quasiConformalStats(quasiConformalError(a->V, b->V, a->F), faceAreas(a->V, a->F));
  const double area0 = totalArea(a->V, a->F), area1 = totalArea(b->V, b->F);
  py::dict d;
  d["q_mean"] = q.mean;
  d["q_max"] = q.max;
  d["area_original"] = area0;
  d["area_deformed"] = area1;
  d["area_change"] = area1 / area0 - 1.0;
  if (a->closed()) {
    const double vol0 = enclosedVolume(a->V, a->F), vol1 = enclosedVolume(b->V, b->F);
    d["volume_original"] = vol0;
    d["volume_deformed"] = vol1;
    d["volume_change"] = vol1 / vol0 - 1.0;
  } else {
    for (const char* key : {"volume_original", "volume_deformed", "volume_change"}) d[key] = py::none();
  }
  return d;
}

} // namespace

void bindTools(py::module_& m) {
  m.def("rho_from_image", &rhoFromImageFile, py::arg("V"), py::arg("F"), py::arg("UV"), py::arg("FUV"),
        py::arg("source"), py::arg("path"), py::arg("scale"),
        "rho_from_image(V, F, UV, FUV, source, path, scale) -> (m,): gray g through the UVs gives (2 g - 1) scale.");
  m.def("displacement_from_image", &displacementFromImageFile, py::arg("V"), py::arg("F"), py::arg("UV"),
        py::arg("FUV"), py::arg("source"), py::arg("path"), py::arg("amplitude"),
        "displacement_from_image(V, F, UV, FUV, source, path, amplitude) -> (n,): amplitude * gray per vertex.");
  m.def("filter_rho", &filterRho, py::arg("V"), py::arg("F"), py::arg("rho"), py::arg("lowpass") = py::none(),
        py::arg("highpass") = py::none(), py::arg("unsharp") = py::none(), py::arg("gain") = 1.0,
        py::arg("invert") = false, py::arg("clamp") = py::none(),
        "filter_rho(V, F, rho, lowpass, highpass, unsharp, gain, invert, clamp) -> (m,): spinpaint-cli filter.");
  m.def("bump_rho", &bumpRho, py::arg("V"), py::arg("F"), py::arg("g"),
        "bump_rho(V, F, g) -> (m,): the rho of the conformal bump of normal offset g per vertex (Figure 20).");
  m.def("project", &project, py::arg("V"), py::arg("F"), py::arg("V_target"), py::arg("blend") = 0.0,
        py::arg("variant") = "standard", py::arg("tolerance") = 1e-10, py::arg("max_iterations") = 100,
        "project(V, F, V_target, blend=0, ...) -> dict: the nearest spin transformation (spinpaint-cli project).");
  m.def("spectrum", &spectrum, py::arg("V"), py::arg("F"), py::arg("count") = 20, py::arg("tolerance") = 1e-6,
        py::arg("vectors") = false, py::arg("spheres") = false,
        "spectrum(V, F, count=20, tolerance=1e-6, vectors=False, spheres=False) -> dict (spinpaint-cli spectrum).");
  m.def("mean_curvature", &meanCurvatureOf, py::arg("V"), py::arg("F"), py::arg("per_face") = false,
        "mean_curvature(V, F, per_face=False) -> (n,) or (m,): H, positive on a sphere, 0 on the boundary.");
  m.def("willmore_energy", &willmoreOf, py::arg("V"), py::arg("F"),
        "willmore_energy(V, F) -> float: the integral of H^2 over the interior vertices.");
  m.def("quasi_conformal_error", &qcError, py::arg("V"), py::arg("F"), py::arg("V2"),
        "quasi_conformal_error(V, F, V2) -> (m,): sigma_max / sigma_min of each face's map from V to V2.");
  m.def("stats", &stats, py::arg("V"), py::arg("F"), py::arg("V2"),
        "stats(V, F, V2) -> dict: q_mean, q_max, area and volume change (spinpaint-cli stats).");
}

} // namespace spin::python
