#pragma once
// The process-wide count of numeric factorisations (SpinSolver's factorizationCount()), counted by every
// factorisation of the solver: E's, the Laplacian's and the boundary systems' (boundary_schur.cpp). Not a
// public header.

namespace spin {

/// Counts one numeric factorisation (factorizationCount()).
void countFactorization();

} // namespace spin
