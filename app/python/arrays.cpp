// The module's errors, its numpy arrays in and out with their checks, and meshes built from arrays.

#include "common.h"

#include <charconv>
#include <cmath>
#include <limits>

namespace spin::python {

// === Errors

const char* codeName(StatusCode code) {
  switch (code) {
  case StatusCode::Ok:
    return "ok";
  case StatusCode::InvalidInput:
    return "invalid_input";
  case StatusCode::IoError:
    return "io_error";
  case StatusCode::FactorizationFailed:
    return "factorization_failed";
  case StatusCode::NotConverged:
    return "not_converged";
  case StatusCode::Cancelled:
    return "cancelled";
  case StatusCode::InternalError:
    return "internal_error";
  }
  return "internal_error";
}

namespace {
py::object errorClass(const char* name) {
  return py::module_::import("spinpaint.errors").attr(name);
}
[[noreturn]] void raise(const py::object& cls, const py::object& instance) {
  PyErr_SetObject(cls.ptr(), instance.ptr());
  throw py::error_already_set();
}
} // namespace

void raiseStatus(const Status& status, const std::string& prefix) {
  const char* cls = "SolveError";
  if (status.code == StatusCode::InvalidInput) cls = "InputError";
  if (status.code == StatusCode::IoError) cls = "WriteError";
  const py::object type = errorClass(cls);
  raise(type, type(prefix + status.message, codeName(status.code)));
}

py::list problemsList(const MeshReport& report) {
  py::list list;
  for (const MeshProblem& p : report.problems) {
    py::list examples;
    for (const ProblemExample& e : p.examples) {
      py::list vertices, faces;
      for (int v : e.objVertices) vertices.append(v - 1);
      for (int f : e.triangles) faces.append(f);
      py::dict d;
      d["text"] = e.text;
      d["line"] = e.line > 0 ? py::object(py::int_(e.line)) : py::object(py::none());
      d["vertices"] = vertices;
      d["faces"] = faces;
      examples.append(d);
    }
    py::dict d;
    d["kind"] = problemKey(p.kind);
    d["title"] = problemTitle(p.kind);
    d["count"] = p.count;
    d["examples"] = examples;
    list.append(d);
  }
  return list;
}

void raiseMeshError(const std::string& message, const MeshReport& report) {
  const py::object type = errorClass("MeshError");
  raise(type, type(message, problemsList(report)));
}

// === Arrays in

namespace {
std::string shapeText(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}
std::string number(double x) { // the shortest text that reads back as x
  char text[40];
  return std::string(text, std::to_chars(text, text + sizeof text, x).ptr);
}
// The argument as a numpy array (lists and other sequences converted), of the given dimensions.
py::array arrayOf(const py::handle& obj, const char* name, const std::string& shape) {
  if (obj.is_none()) throw py::value_error(std::string(name) + " is None; it must be an array of shape " + shape);
  py::array a = py::array::ensure(obj);
  if (!a) {
    PyErr_Clear();
    throw py::value_error(std::string(name) + " is not an array (of shape " + shape + ")");
  }
  return a;
}
void requireReal(const py::array& a, const char* name, const std::string& shape) {
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw py::value_error(std::string(name) + " must hold real numbers (float64), not dtype " +
                          std::string(py::str(a.dtype())) + " (shape " + shape + ")");
}
void requireShape(const py::array& a, const char* name, Eigen::Index rows, Eigen::Index cols,
                  const std::string& shape) {
  const bool ok = cols < 0 ? a.ndim() == 1 && (rows < 0 || a.shape(0) == rows)
                           : a.ndim() == 2 && a.shape(1) == cols && (rows < 0 || a.shape(0) == rows);
  if (!ok) throw py::value_error(std::string(name) + " must have shape " + shape + ", not " + shapeText(a));
  if (a.shape(0) >= std::numeric_limits<int>::max() / 4)
    throw py::value_error(std::string(name) + " has too many rows (" + std::to_string(a.shape(0)) + ")");
}
std::string dims(Eigen::Index rows, const char* rowName, Eigen::Index cols) {
  const std::string r = rows < 0 ? rowName : std::to_string(rows);
  return cols < 0 ? "(" + r + ",)" : "(" + r + ", " + std::to_string(cols) + ")";
}
// Copies a real array of `cols` columns (cols < 0: a vector), checking every value is finite.
Eigen::MatrixXd realValues(const py::array& a, const char* name, Eigen::Index cols, double limit) {
  using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;
  const Doubles d = Doubles::ensure(a);
  if (!d) throw py::error_already_set();
  const Eigen::Index rows = a.shape(0), c = cols < 0 ? 1 : cols;
  Eigen::MatrixXd out(rows, c);
  const double* p = d.data();
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index j = 0; j < c; ++j) {
      const double x = p[i * c + j];
      if (!std::isfinite(x) || std::abs(x) > limit) {
        const std::string place = cols < 0
                                      ? std::string(name) + "[" + std::to_string(i) + "]"
                                      : std::string(name) + "[" + std::to_string(i) + ", " + std::to_string(j) + "]";
        throw py::value_error(place + " is " + number(x) +
                              (std::isfinite(x) ? ": every value must be at most " + number(limit) + " in magnitude"
                                                : ": every value must be finite"));
      }
      out(i, j) = x;
    }
  return out;
}
} // namespace

Eigen::MatrixX3d positionsArg(const py::handle& obj, const char* name) {
  const py::array a = arrayOf(obj, name, "(n, 3)");
  requireReal(a, name, "(n, 3)");
  requireShape(a, name, -1, 3, "(n, 3)");
  if (a.shape(0) == 0) throw py::value_error(std::string(name) + " has no vertices (shape (0, 3))");
  return realValues(a, name, 3, kMaxObjCoordinate);
}

Eigen::MatrixX3i facesArg(const py::handle& obj, const char* name, Eigen::Index nVertices, const char* rowsOf) {
  const py::array a = arrayOf(obj, name, "(m, 3)");
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u')
    throw py::value_error(std::string(name) + " must hold integers (int32 or int64), not dtype " +
                          std::string(py::str(a.dtype())));
  requireShape(a, name, -1, 3, "(m, 3)");
  if (a.shape(0) == 0) throw py::value_error(std::string(name) + " has no faces (shape (0, 3))");
  using Longs = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;
  const Longs d = Longs::ensure(a);
  if (!d) throw py::error_already_set();
  const Eigen::Index rows = a.shape(0);
  Eigen::MatrixX3i F(rows, 3);
  const std::int64_t* p = d.data();
  for (Eigen::Index i = 0; i < rows; ++i)
    for (int j = 0; j < 3; ++j) {
      const std::int64_t v = p[3 * i + j];
      if (v < 0 || v >= nVertices)
        throw py::value_error(std::string(name) + "[" + std::to_string(i) + ", " + std::to_string(j) +
                              "] = " + std::to_string(v) + " is out of range: " + rowsOf + " has " +
                              std::to_string(nVertices) + " rows (indices are 0-based)");
      F(i, j) = static_cast<int>(v);
    }
  return F;
}

Eigen::VectorXd valuesArg(const py::handle& obj, const char* name, Eigen::Index count, const char* what) {
  const std::string shape = dims(count, "k", -1);
  const py::array a = arrayOf(obj, name, shape);
  requireReal(a, name, shape);
  if (a.ndim() != 1 || a.shape(0) != count)
    throw py::value_error(std::string(name) + " must have one value per " + what + ", shape " + shape + ", not " +
                          shapeText(a));
  return realValues(a, name, -1, HUGE_VAL).col(0);
}

Eigen::MatrixX2d uvArg(const py::handle& obj, const char* name) {
  const py::array a = arrayOf(obj, name, "(k, 2)");
  requireReal(a, name, "(k, 2)");
  requireShape(a, name, -1, 2, "(k, 2)");
  return realValues(a, name, 2, kMaxObjCoordinate);
}

Eigen::MatrixXd realMatrixArg(const py::handle& obj, const char* name, Eigen::Index rows, Eigen::Index cols) {
  const std::string shape = dims(rows, "k", cols);
  const py::array a = arrayOf(obj, name, shape);
  requireReal(a, name, shape);
  requireShape(a, name, rows, cols, shape);
  return realValues(a, name, cols, HUGE_VAL);
}

// === Arrays out

py::array_t<double> toArray(const Eigen::MatrixXd& m) {
  py::array_t<double> a({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  auto w = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) w(i, j) = m(i, j);
  return a;
}

py::array_t<double> toVector(const Eigen::VectorXd& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.data(), v.data() + v.size(), a.mutable_data());
  return a;
}

py::array_t<std::int64_t> toIndexArray(const Eigen::MatrixX3i& m) {
  py::array_t<std::int64_t> a({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(3)});
  auto w = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (int j = 0; j < 3; ++j) w(i, j) = m(i, j);
  return a;
}

py::array_t<std::int32_t> toIntVector(const std::vector<int>& v) {
  py::array_t<std::int32_t> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// === Meshes from arrays

std::shared_ptr<TriMesh> meshFromModel(const ObjModel& model, bool requireSolvable, const std::string& name) {
  auto mesh = std::make_shared<TriMesh>();
  Status s;
  {
    py::gil_scoped_release release;
    s = buildTriMeshReporting(model, *mesh);
  }
  if (!s.ok()) raiseStatus(s);
  if (requireSolvable && !mesh->problems.empty()) {
    const MeshReport& r = mesh->problems;
    raiseMeshError((name.empty() ? "" : name + ": ") + r.problems.front().examples.front().text +
                       " (in all: " + r.summary() + "; spinpaint.repair fixes these)",
                   r);
  }
  return mesh;
}

std::shared_ptr<TriMesh> meshFromArrays(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, bool requireSolvable) {
  return meshFromModel(modelFromArrays(V, F), requireSolvable);
}

Eigen::MatrixX3d toInputRows(const TriMesh& mesh, const Eigen::MatrixX3d& V, const Eigen::MatrixX3d& positions) {
  Eigen::MatrixX3d out = V;
  for (int v = 0; v < mesh.nVertices(); ++v) out.row(mesh.vertexToObj[v]) = positions.row(v);
  return out;
}

Eigen::MatrixXd fieldToInputRows(const TriMesh& mesh, Eigen::Index rows, const Eigen::MatrixXd& field,
                                 const Eigen::RowVectorXd& fill) {
  Eigen::MatrixXd out = fill.replicate(rows, 1);
  for (int v = 0; v < mesh.nVertices(); ++v) out.row(mesh.vertexToObj[v]) = field.row(v);
  return out;
}

Eigen::MatrixXd toMeshRows(const TriMesh& mesh, const Eigen::MatrixXd& input) {
  Eigen::MatrixXd out(mesh.nVertices(), input.cols());
  for (int v = 0; v < mesh.nVertices(); ++v) out.row(v) = input.row(mesh.vertexToObj[v]);
  return out;
}

} // namespace spin::python
