#pragma once
// The one place that fixes SpinPaint's quaternion conventions. Change them here only.
//
// === Components
//   q = w + x i + y j + z k, stored in the order (w, x, y, z); i^2 = j^2 = k^2 = ijk = -1.
//   A point (x, y, z) of R^3 is the imaginary quaternion x i + y j + z k (paper, Sec. 3).
//
// === Matrices (paper, Sec. 5.1)
//   Quaternion matrices act by LEFT multiplication: (X lambda)_r = sum_c X_rc * lambda_c (Hamilton product in
//   that order). The real 4x4 block of an entry q = a + b i + c j + d k is
//       [ a -b -c -d ]
//       [ b  a -d  c ]
//       [ c  d  a -b ]
//       [ d -c  b  a ]
//   and the real transpose of a quaternion matrix's real form is the form of its conjugate transpose X^H.
//
// === Complex form (what the solver factorises)
//   q = p1 + j p2 with the complex numbers p1 = w + x i, p2 = y - z i. Left multiplication by q acts on the
//   pair (r1, r2) of r = r1 + j r2 as the 2x2 complex block
//       [ p1  -conj(p2) ]
//       [ p2   conj(p1) ]
//   so a quaternion-Hermitian |V| x |V| matrix is exactly a complex Hermitian 2|V| x 2|V| matrix, with half the
//   storage and a quarter of the flops of the real 4|V| form. Vertex v owns complex unknowns 2v (r1) and 2v+1 (r2).

#include <Eigen/Core>
#include <cmath>
#include <complex>

namespace spin {

struct Quaternion {
  double w = 0.0, x = 0.0, y = 0.0, z = 0.0;

  constexpr Quaternion() = default;
  constexpr Quaternion(double w_, double x_, double y_, double z_) : w(w_), x(x_), y(y_), z(z_) {}
  static constexpr Quaternion real(double s) { return {s, 0.0, 0.0, 0.0}; }
  static Quaternion imaginary(const Eigen::Vector3d& v) { return {0.0, v.x(), v.y(), v.z()}; }

  Eigen::Vector3d im() const { return {x, y, z}; }
  Quaternion conj() const { return {w, -x, -y, -z}; }
  double norm2() const { return w * w + x * x + y * y + z * z; }
  double norm() const { return std::sqrt(norm2()); }

  Quaternion operator+(const Quaternion& q) const { return {w + q.w, x + q.x, y + q.y, z + q.z}; }
  Quaternion operator-(const Quaternion& q) const { return {w - q.w, x - q.x, y - q.y, z - q.z}; }
  Quaternion operator-() const { return {-w, -x, -y, -z}; }
  Quaternion operator*(double s) const { return {w * s, x * s, y * s, z * s}; }
  Quaternion& operator+=(const Quaternion& q) {
    w += q.w, x += q.x, y += q.y, z += q.z;
    return *this;
  }
  // Hamilton product.
  Quaternion operator*(const Quaternion& q) const {
    return {w * q.w - x * q.x - y * q.y - z * q.z, w * q.x + x * q.w + y * q.z - z * q.y,
            w * q.y - x * q.z + y * q.w + z * q.x, w * q.z + x * q.y - y * q.x + z * q.w};
  }

  // === Complex form (see the header comment)
  std::complex<double> p1() const { return {w, x}; }
  std::complex<double> p2() const { return {y, -z}; }
  static Quaternion fromComplex(std::complex<double> p1, std::complex<double> p2) {
    return {p1.real(), p1.imag(), p2.real(), -p2.imag()};
  }

  // The real 4x4 block of left multiplication by this quaternion (paper, Sec. 5.1).
  Eigen::Matrix4d leftMatrix() const {
    Eigen::Matrix4d m;
    m << w, -x, -y, -z, x, w, -z, y, y, z, w, -x, z, -y, x, w;
    return m;
  }
};

inline Quaternion operator*(double s, const Quaternion& q) {
  return q * s;
}

} // namespace spin
