#pragma once
// The spectrum of the discrete Dirac operator (paper Sec. 6.2, Figure 8): the eigenvalues of smallest |gamma| of
// the generalized problem D*D lambda = gamma B*D lambda (Eq. 6 with rho = 0), and their eigenvectors.
//
// Constants are in the kernel of both sides (D 1 = 0), so the pencil is singular there: the constant eigenspace
// is reported as gamma = 0 and deflated, and block Lanczos in the D*D inner product finds the rest as the
// largest |theta| = 1/|gamma| of (D*D)^{-1} B*D. Every quaternionic eigenvalue is 4 real ones (lambda q is an
// eigenvector for every quaternion q); the block size covers the exact degeneracies a symmetric mesh keeps.

#include "spin/base/cancel.h"
#include "spin/base/status.h"
#include "spin/mesh/tri_mesh.h"

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

namespace spin {

struct DiracSpectrum {
  Status status;
  std::vector<double> eigenvalues;       // K quaternionic eigenvalues, ascending by |gamma| (constants first)
  std::vector<Eigen::MatrixX4d> vectors; // their eigenvectors, #V quaternions each
  std::vector<double> residuals;         // |D*D l - gamma B*D l| / (|gamma| |B*D l|); 0 for the constants
  int solves = 0;                        // linear solves with the factor of D*D
  double seconds = 0;
};

/// Hears how far a run is: the estimated fraction of its time done (0 during the factorisation, whose length is
/// not known beforehand; then the time so far over the time extrapolated to the basis size the run is estimated
/// to end at; never decreasing, below 1 until it returns) and the stage, a static string.
using SpectrumProgress = std::function<void(double fraction, const char* stage)>;

/// The K quaternionic eigenvalues of smallest |gamma| (K >= 1). Needs a closed mesh (B*D is Hermitian there).
/// `cancel` is polled every Lanczos block (then Cancelled); `progress`, when given, hears every block.
DiracSpectrum diracSpectrum(const TriMesh& mesh, int K, double tolerance = 1e-6,
                            const CancelToken& cancel = CancelToken(), const SpectrumProgress& progress = nullptr);

/// The JSON of `spinpaint-cli spectrum --json` (its keys: command, input, count, eigenvalues (4K real ones),
/// quaternionic, residuals, solves, seconds, and the mesh keys of meshSummaryJson), pretty-printed.
std::string spectrumJson(const DiracSpectrum& spectrum, const TriMesh& mesh, const std::string& input, int K);
/// The mesh keys every --json output has: vertices, faces, edges, boundary_loops, genus, components,
/// euler_characteristic, has_uv (one JSON object).
std::string meshSummaryJson(const TriMesh& mesh);

} // namespace spin
