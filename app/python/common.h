#pragma once
// What the files of the Python module share: the errors raised (spinpaint/errors.py's classes), numpy arrays in
// and out with their checks, meshes built from arrays, and the interruptible run of long work.

#include "core_api.h"

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <string>
#include <vector>

namespace spin::python {

namespace py = pybind11;

// === Errors: a failed Status raises spinpaint.errors' class for its code (InputError, WriteError, SolveError),
// carrying the message and the code's name; a mesh whose problems stop the solve raises MeshError with .problems.

/// "invalid_input", "io_error", "factorization_failed", "not_converged", "cancelled", "internal_error".
const char* codeName(StatusCode code);
[[noreturn]] void raiseStatus(const Status& status, const std::string& prefix = "");
/// The list of dicts of Mesh.problems and MeshError.problems: {kind, title, count, examples: [{text, line,
/// vertices, faces}]} with vertices 0-based rows of V (in the model's `v` order) and faces 0-based rows of F.
py::list problemsList(const MeshReport& report);
[[noreturn]] void raiseMeshError(const std::string& message, const MeshReport& report);

// === Arrays in: each check names the argument and, for a bad value, its place ("V[12, 2] is nan").

/// (n, 3) finite real numbers of magnitude at most kMaxObjCoordinate, n >= 1 (any real dtype, converted).
Eigen::MatrixX3d positionsArg(const py::handle& obj, const char* name);
/// (m, 3) integers (int32, int64 or any integer dtype), m >= 1, every index in [0, nVertices).
Eigen::MatrixX3i facesArg(const py::handle& obj, const char* name, Eigen::Index nVertices, const char* rowsOf = "V");
/// (count,) finite real numbers; `what` says per what ("face", "vertex").
Eigen::VectorXd valuesArg(const py::handle& obj, const char* name, Eigen::Index count, const char* what);
/// (k, 2) finite real numbers (texture coordinates), k >= 0.
Eigen::MatrixX2d uvArg(const py::handle& obj, const char* name);
/// (rows, cols) finite real numbers, any rows when rows < 0.
Eigen::MatrixXd realMatrixArg(const py::handle& obj, const char* name, Eigen::Index rows, Eigen::Index cols);

// === Arrays out (copies the caller owns)
py::array_t<double> toArray(const Eigen::MatrixXd& m);
py::array_t<double> toVector(const Eigen::VectorXd& v);
py::array_t<std::int64_t> toIndexArray(const Eigen::MatrixX3i& m);
py::array_t<std::int32_t> toIntVector(const std::vector<int>& v);

// === Meshes from arrays

/// The mesh of V (every row a vertex, unused rows allowed) and triangles F, built with the problem report.
/// @param requireSolvable raise MeshError when a problem stops the solve (as the CLI's loadInput refuses it)
std::shared_ptr<TriMesh> meshFromArrays(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, bool requireSolvable);
/// The same from a model (a file's or a generated one).
std::shared_ptr<TriMesh> meshFromModel(const ObjModel& model, bool requireSolvable, const std::string& name = "");
/// The model that arrays stand for (bind_mesh.cpp): the source's (a _Source: the model they were read with) with
/// V's positions and UV's values when F and FUV are still its triangles and corners; else triangles of the arrays.
ObjModel modelOf(const py::handle& V, const py::handle& F, const py::handle& UV, const py::handle& FUV,
                 const py::handle& source);
/// Positions of the mesh's vertices (TriMesh order, rows of `positions`) put back at their rows of V; the rows of
/// unused vertices keep `V`'s.
Eigen::MatrixX3d toInputRows(const TriMesh& mesh, const Eigen::MatrixX3d& V, const Eigen::MatrixX3d& positions);
/// A per-vertex field of the mesh (TriMesh order) at the rows of V (`fill` for unused rows).
Eigen::MatrixXd fieldToInputRows(const TriMesh& mesh, Eigen::Index rows, const Eigen::MatrixXd& field,
                                 const Eigen::RowVectorXd& fill);
/// Rows of an input array (one per row of V) in the mesh's vertex order.
Eigen::MatrixXd toMeshRows(const TriMesh& mesh, const Eigen::MatrixXd& input);

// === Long work: run on another thread with the GIL released, while this thread checks for signals (Ctrl+C)
// every 50 ms. When a signal handler raises (KeyboardInterrupt), the token passed to `work` is cancelled, the
// work is waited for and the handler's exception is raised. An exception thrown by `work` is raised here.
void runInterruptible(const std::function<void(const CancelToken&)>& work);
/// The same without a cancel token (work that cannot stop early): the GIL released, signals handled after it.
void runWithoutGil(const std::function<void()>& work);

// === The parts of the module (one file each)
void bindMesh(py::module_& m);
void bindSolver(py::module_& m);
void bindTools(py::module_& m);

} // namespace spin::python
