#pragma once
// The tolerances the numerics share, each named with what it guards, so that the places that must agree do.

#include <algorithm>
#include <cmath>

namespace spin {

/// A triangle is degenerate when its area is at most this times its longest edge squared (a sliver whose
/// height is below 2e-12 of its longest edge: its cotan weights and normal are noise). The problem report
/// (tri_mesh.cpp) and the repair (mesh_repair.cpp) use the same rule, so a repaired mesh has no such face.
constexpr double kDegenerateAreaRatio = 1e-12;

inline bool isDegenerateTriangle(double area, double longestEdge2) {
  return !(area > kDegenerateAreaRatio * longestEdge2);
}

/// An eigenvalue gamma with |gamma| at most this times the mean diagonal of E counts as zero: the relative
/// eigen residual is then measured against the diagonal instead of gamma (which would divide by noise), and the
/// generalized variant's zero eigenvalue is not a solution.
constexpr double kNearZeroEigenvalue = 1e-9;

inline bool isNearZeroEigenvalue(double gamma, double diagonalScale) {
  return std::abs(gamma) <= kNearZeroEigenvalue * diagonalScale;
}

/// The diagonal shifts a factorisation tries, relative to the matrix's mean diagonal, in order: none (the exact
/// matrix), then the smallest that makes a singular E (rho = 0 on a closed surface: constants in its kernel)
/// factorisable while keeping its eigenvectors.
inline constexpr double kShiftLadder[] = {0.0, 1e-12, 1e-9, 1e-6};

/// a / b for a magnitude b that may be zero: b is taken as at least 1e-300 (a ratio of a zero vector is 0,
/// never a NaN). For residuals and weights, where b >= 0.
inline double safeRatio(double a, double b) {
  return a / std::max(b, 1e-300);
}

} // namespace spin
