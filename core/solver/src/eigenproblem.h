#pragma once
// What SpinSolver::solve and preview ask of a variant (spin/solver/variants.h): the scaling its E is assembled
// in, the matrices it assembles for rho, and lambda from E's factor. One file per variant (variant_*.cpp); the
// table in variants.cpp pairs each with its VariantInfo. Not a public header.

#include "spin_solver_internals.h"

namespace spin {

class Eigenproblem {
public:
  virtual ~Eigenproblem() = default;
  /// The per-vertex scaling S that E is assembled in: lambda = S lambda-hat, E = S A^H M_F A S (the preview's
  /// factor is of the same E).
  virtual const Eigen::VectorXd& scale(const SpinSolver::Internals& d) const = 0;
  /// d.E for rho in the scaling above, and whatever else the variant needs (Eq. 6's right side).
  virtual void assemble(SpinSolver::Internals& d, const Eigen::VectorXd& rho) const;
  /// lambda (complex form, unscaled) from the factor of d.E, starting from `start` (unscaled), with the eigen
  /// fields of `result` (eigenvalue, residual and its floor, iterations, converged; a failed status when it did
  /// not converge, and d.factorVector). @return false when cancelled (result.status says so)
  virtual bool solve(SpinSolver::Internals& d, const Eigen::VectorXcd& start, const SpinOptions& options,
                     const CancelToken& cancel, SpinResult& result, Eigen::VectorXcd& lambda) const = 0;
};

/// A variant: its entry of the table and its eigenproblem.
struct Variant {
  VariantInfo info;
  const Eigenproblem& problem;
};
const Variant& variant(EigenVariant v);

/// Eq. 7's smallest eigenvector of the factored d.E in the scaling S by Lanczos (the first stage of Eq. 6 too),
/// with the spurious kernel of a coarse open part lifted out when `lift` (spin_solver_kernel.cpp). Fills lambda
/// and result as Eigenproblem::solve does. @return false when cancelled
bool smallestEigenvector(SpinSolver::Internals& d, const Eigen::VectorXd& S, const Eigen::VectorXcd& start, bool lift,
                         const SpinOptions& options, const CancelToken& cancel, SpinResult& result,
                         Eigen::VectorXcd& lambda);

} // namespace spin
