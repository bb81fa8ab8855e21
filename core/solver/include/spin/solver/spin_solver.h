#pragma once
// Spin transformations of a triangle mesh (Crane, Pinkall, Schröder 2011): for a change of mean-curvature
// half-density rho per face, the similarity field lambda (the eigenproblem of Eq. 6 or 7) and the new surface
// (the Poisson problem of Sec. 5.6, edge vectors of Eq. 8).
//
// SpinSolver is stateful, one per mesh: the pattern of E, its symbolic analysis and the Laplacian factor are
// made once; each solve() assembles new values, factorises and iterates; preview() reuses the previous
// factor as a preconditioner for cheap live updates. Use it from one thread at a time; cancellation is polled
// between stages and iterations.

#include "spin/base/cancel.h"
#include "spin/base/status.h"
#include "spin/mesh/tri_mesh.h"
#include "spin/solver/variants.h"

#include <Eigen/Core>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace spin {

enum class Placement {
  Original, // the input's frame and units: centroid, total area and orientation matched (best similarity)
  Unit      // SpinXForm's: centred at the mean vertex, largest vertex norm 1
};

const char* placementName(Placement p);
bool parsePlacement(const std::string& name, Placement& out);

/// Boundary conditions on meshes with boundary (paper Sec. 4.3 and 5.7).
enum class BoundaryCondition {
  Free,   // the natural boundary (no condition): the smallest eigenvalue is not isolated on a disk, docs/method.md
  Keep,   // the new boundary keeps the direction of its tangents
  Rotate, // every boundary tangent turned by rotateDegrees about the surface normal
  Given   // targetTangents: a unit target tangent per boundary vertex
};

/// The tangent T of a boundary vertex, which a boundary condition turns into T~ (Sec. 7.4).
enum class BoundaryTangent {
  Outgoing, // the boundary edge leaving the vertex (the paper's choice)
  Central   // the normalised difference of the next and the previous boundary vertex (both edges' average)
};
const char* boundaryTangentName(BoundaryTangent t);
/// The target direction of the boundary edge a -> b (direction `edge` before), from the tangents T and targets
/// T~ at its ends: the edge turned by the rotation that takes T_a to T~_a (Outgoing: T_a is the edge, so this is
/// T~_a), or by the mean of the rotations at a and b (Central). Kept tangents give the edge itself.
Eigen::Vector3d boundaryEdgeTarget(const Eigen::Vector3d& edge, const Eigen::Vector3d& tangentA,
                                   const Eigen::Vector3d& targetA, const Eigen::Vector3d& tangentB,
                                   const Eigen::Vector3d& targetB, BoundaryTangent kind);

struct SpinOptions {
  EigenVariant variant = EigenVariant::Standard;
  BoundaryCondition boundary = BoundaryCondition::Free;
  double rotateDegrees = 0; // for Rotate
  // Central by default: measured more conformal than the outgoing edge on every boundary case of the tests and
  // the docs (Q_mean 1.0555 against 1.0925 on the coarse bumpy cap; docs/method.md, "Boundary conditions").
  BoundaryTangent boundaryTangent = BoundaryTangent::Central;
  std::vector<Eigen::Vector3d> targetTangents; // for Given: #V (TriMesh order), used at boundary vertices
  // With a boundary condition: the reconstruction makes the new boundary's tangents (as boundaryTangent defines
  // them) parallel to their targets (a constrained Poisson solve; Sec. 5.7's "edges parallel to T~"), falling
  // back to a weighted compromise where that would fold an edge or make a rim triangle degenerate. false (the
  // default): the plain Poisson solve, tangents within a few degrees and more conformal (docs/method.md).
  bool exactBoundaryEdges = false;
  // With exactBoundaryEdges: the weight of the edge directions against the Poisson energy. Infinite: every
  // boundary edge exactly parallel to its target (Lagrange multipliers); finite: a least-squares compromise
  // (the penalty weight * |component of the edge across its target|^2 added to the Poisson energy), which can
  // follow targets that no closed boundary can meet without collapsing edges.
  double boundaryEdgeWeight = HUGE_VAL;
  Placement placement = Placement::Original;
  double tolerance = 1e-10;   // relative eigen residual |E l - gamma l| / (|gamma| |l|) to stop at
  int maxIterations = 100;    // linear solves before NotConverged
  bool warmStart = true;      // start from the previous lambda of this solver, when there is one
  int previewIterations = 2;  // preconditioned Rayleigh-Ritz steps of preview() (docs/method.md: accuracy per step)
  bool computeQuality = true; // per-face quasi-conformal error of the result
};

/// Seconds spent per mesh, once (wall clock, consecutive): the cotan weights and the Laplacian (`pattern`), the
/// fill-reducing ordering of the vertex graph (nested dissection, with the Laplacian's symbolic analysis; E's
/// pattern and the areas are built beside it on the calling thread, and this is the longer of the two), E's
/// symbolic analysis in that order expanded to 2x2 blocks, and the Laplacian's numeric factor; and the proxy for
/// previews, when one was prepared (prepareProxyPreview).
struct SetupTimes {
  double pattern = 0, ordering = 0, analysis = 0, laplacian = 0, proxy = 0;
  int cachedOrderings = 0; // orderings read from an OrderingCache (one per part) instead of computed
  double total() const { return pattern + ordering + analysis + laplacian + proxy; }
};
/// Seconds spent per rho.
struct UpdateTimes {
  double assembly = 0, factorization = 0, iterations = 0, poisson = 0, quality = 0;
  double total() const { return assembly + factorization + iterations + poisson + quality; }
};

/// One connected part of a mesh of several (SpinResult::parts).
struct PartStats {
  int faces = 0;
  bool rigid = false; // fewer than kMinPartFaces triangles: left as it is
  double qMean = 1, qMax = 1;
  double eigenvalue = 0, eigenResidual = 0;
  bool converged = true;
  int iterations = 0;
};

struct SpinResult {
  Status status;
  Eigen::MatrixX3d positions;       // #V by 3 (TriMesh order), placed as asked
  Eigen::MatrixX4d lambda;          // #V quaternions (w x y z), mean |lambda|^2 = 1
  double eigenvalue = 0;            // gamma
  double eigenResidual = 0;         // relative residual of the eigen equation (docs/cli.md)
  double residualFloor = 0;         // the smallest relative residual double precision can show here (docs/cli.md)
  int iterations = 0;               // linear solves with the factor
  bool converged = false;           // residual below max(tolerance, residualFloor); spinxform: below tolerance
  double poissonResidual = 0;       // |L f - b| / |b| of the Poisson system
  double integrabilityResidual = 0; // sum w |df - e~|^2 / sum w |e~|^2 (Sec. 5.6's r, relative)
  double shift = 0;                 // diagonal shift used in the factorisation (0 unless E was singular)
  double boundaryEdgeWeight = 0;    // the weight the boundary edges' directions got (infinite: exact; 0: none)
  bool preview = false;             // from preview(): previous factor, fixed number of steps
  Eigen::VectorXd qcPerFace;        // #F quasi-conformal error (Sec. 6.1)
  double qMean = 1, qMax = 1;       // area-weighted mean over every part, and the largest
  UpdateTimes times;
  std::vector<PartStats> parts; // a mesh of several parts: each part's own (empty for one part)
};

/// A quasi-conformal error above this on a face is far from conformal: a result with one is reported, whatever
/// its residual says (qualityWarning).
constexpr double kPoorQuality = 2.0;
/// "" when every face of the result has Q below kPoorQuality; else what is wrong and where: how many faces, the
/// worst part (of several) and up to five of its worst faces by their number in the mesh (1-based, as the
/// result's qcPerFace), e.g. "Q_max 123.9: 41 faces have Q above 2, most in part 7 of 275 (faces 1021, ...)".
std::string qualityWarning(const SpinResult& result, const TriMesh& mesh);

/// What to know before solving an open mesh with the free (natural) boundary: "the mesh has 3 boundary loops;
/// with the free (natural) boundary the smallest eigenvalue is not isolated, so the result may not be conformal
/// near the boundary" (each front end adds how to prescribe the boundary there); "" for a closed mesh or another
/// boundary condition.
std::string freeBoundaryNote(const TriMesh& mesh, const SpinOptions& options);

/// Whether (rho, options) asks for nothing, so that the spin transformation is the identity (lambda = 1) and the
/// input comes back as it is, nothing factorised or even set up (a solve would spend a whole set-up and
/// factorisation, seconds on a large mesh, to give the input back):
/// - rho exactly 0 everywhere with the free boundary or the kept one (T~ = T), any variant;
/// - rho one constant c on a closed surface with the standard variant (Eq. 7). There A 1 = (D - c) 1 = -c on
///   every face and A^H M_F 1 = 0 around every vertex of a closed surface, so lambda = 1 is an exact eigenvector
///   of E for every c (eigenvalue c^2 / mean(M_V^-1/2)^2), and the solve, which starts from lambda = 1, stays
///   there (1 solve). For a large |c| E can have a smaller eigenvalue elsewhere, which a solve started from
///   another lambda might find; the identity, like the cold solve, is lambda = 1. Not for the generalized
///   variant (from c ~ 2 on the unit sphere its iteration leaves lambda = 1) or SpinXForm's (identity on the
///   right: lambda = 1 is an eigenvector only where all vertex areas are equal).
bool isIdentityRequest(const TriMesh& mesh, const Eigen::VectorXd& rhoPerFace, const SpinOptions& options);
/// The identity's result for a valid mesh: positions = mesh.V bit for bit (Placement::Original) or centred and
/// scaled to radius 1 (Unit), lambda = 1, residuals 0, Q = 1, converged, no iterations; gamma the eigenvalue
/// of lambda = 1 for the constant `rho` (0 for rho = 0).
SpinResult identityResult(const TriMesh& mesh, const SpinOptions& options, double rho = 0.0);
/// Numeric factorisations done in this process (E, the Laplacian, the boundary systems): for the tests that a
/// request needing none does none.
std::uint64_t factorizationCount();

/// A mesh of several connected parts is solved part by part: each part its own eigenproblem and factor, placed
/// by its own best similarity in the original frame (Placement::Original; Unit normalises the assembled result),
/// so the model stays assembled. Parts below this many triangles stay rigid.
constexpr int kMinPartFaces = 4;

class ProxyPreview;  // proxy_preview.h
class OrderingCache; // ordering_cache.h

class SpinSolver {
public:
  /// Does the per-mesh set-up (per part for a mesh of several); check setupStatus() before solving. The cancel
  /// token is polled between the set-up's stages (and parts): a cancelled set-up stops at the next one with
  /// setupStatus() Cancelled, and the solver can only be thrown away.
  /// With `orderings`, the vertex graph's ordering is read from that cache when it holds one for this mesh's
  /// connectivity (SetupTimes::cachedOrderings counts them) and stored there after it is computed.
  explicit SpinSolver(std::shared_ptr<const TriMesh> mesh, const CancelToken& cancel = CancelToken(),
                      std::shared_ptr<const OrderingCache> orderings = nullptr);
  ~SpinSolver();
  SpinSolver(const SpinSolver&) = delete;
  SpinSolver& operator=(const SpinSolver&) = delete;

  const Status& setupStatus() const;
  const SetupTimes& setupTimes() const;
  const TriMesh& mesh() const;

  /// Full update: assemble, factorise, iterate to options.tolerance, reconstruct.
  SpinResult solve(const Eigen::VectorXd& rhoPerFace, const SpinOptions& options,
                   const CancelToken& cancel = CancelToken());

  /// Live-preview update: options.previewIterations preconditioned steps with the factor of the last solve()
  /// (no refactorisation), warm-started from the last lambda: the correction of the factor, with the factored
  /// matrix's own smallest eigenvector deflated, and Rayleigh-Ritz over the quaternionic span of lambda and the
  /// correction. Falls back to solve() when there is no previous factor for this variant, and under a boundary
  /// condition (its factor and reconstruction are the free problem's).
  SpinResult preview(const Eigen::VectorXd& rhoPerFace, const SpinOptions& options,
                     const CancelToken& cancel = CancelToken());

  /// Makes preview() of a large mesh solve on a coarse proxy (proxy_preview.h) instead of stepping with the
  /// previous factor: for the mesh, or each part of a mesh of several, with at least minFaces triangles, a proxy
  /// of about targetFaces is built (once; seconds at a million faces). Applies to the free boundary (or a closed
  /// surface) and the Standard and Generalized variants; other previews keep the previous factor. A part whose
  /// decimation fails keeps it too. Returns the number of parts (1 for a mesh of one) that got a proxy; 0 when
  /// none is large enough or the set-up failed, -1 when cancelled.
  int prepareProxyPreview(int minFaces, int targetFaces, const CancelToken& cancel = CancelToken());
  /// The parts that preview on a proxy (0: none).
  int proxyPreviewParts() const;

  /// The surface of a given similarity field (#V quaternions): Poisson reconstruction (Eq. 8, Sec. 5.6),
  /// placement and quality only (e.g. the Dirac spheres of Figure 9). Leaves the warm start alone.
  SpinResult reconstruct(const Eigen::MatrixX4d& lambda, const SpinOptions& options);

  /// The unit tangents T of the boundary vertices (#V, zero inside): the outgoing boundary edge (Sec. 7.4), or
  /// the central difference.
  Eigen::MatrixX3d boundaryTangents(BoundaryTangent kind = BoundaryTangent::Outgoing) const;

  /// The lambda of the last solve() that succeeded (#V quaternions) and the rho it was for; serial changes with
  /// every such solve. False when there is none, or when a preview or a reconstruction moved the warm start
  /// since (the proxy preview's base, proxy_preview.h). One part only (false for a mesh of several).
  bool lastSolved(Eigen::MatrixX4d& lambda, const Eigen::VectorXd*& rho, std::uint64_t& serial) const;
  /// lastSolved()'s serial without its lambda (0: none).
  std::uint64_t lastSolvedSerial() const;

  /// Forgets the previous lambda (the next solve starts from lambda = 1).
  void resetWarmStart();

  /// Boundary conditions are solved through the boundary's Schur complement up to this many boundary vertices
  /// (default 1200: its dense parts take 2 x (4 |B|)^2 doubles), through a factor of the reduced matrix beyond.
  /// For tests and benchmarks; takes effect before the first boundary solve.
  void setBoundarySchurLimit(int boundaryVertices);

  /// The solver's state: opaque outside the solver's sources (spin_solver_internals.h), where the variants'
  /// eigenproblems (eigenproblem.h) work on it.
  struct Internals;

private:
  struct Parts; // spin_solver_parts.cpp
  std::unique_ptr<Internals> d_;
  std::unique_ptr<Parts> parts_;
  std::unique_ptr<ProxyPreview> proxy_;
  void setUpParts(const CancelToken& cancel, const std::shared_ptr<const OrderingCache>& orderings);
  enum class PartCall { Solve, Preview };
  SpinResult solveParts(const Eigen::VectorXd& rho, const SpinOptions& options, const CancelToken& cancel,
                        PartCall call);
  SpinResult reconstructParts(const Eigen::MatrixX4d& lambda, const SpinOptions& options);
};

} // namespace spin
