#include "spin/numerics/dirac.h"

#include <Eigen/Geometry>
#include <algorithm>

namespace spin {

using cd = std::complex<double>;

Eigen::VectorXcd toComplexForm(const Eigen::MatrixX4d& q) {
  Eigen::VectorXcd c(2 * q.rows());
  for (int v = 0; v < q.rows(); ++v) {
    const Quaternion h(q(v, 0), q(v, 1), q(v, 2), q(v, 3));
    c[2 * v] = h.p1();
    c[2 * v + 1] = h.p2();
  }
  return c;
}

Eigen::MatrixX4d fromComplexForm(const Eigen::VectorXcd& c) {
  Eigen::MatrixX4d q(c.size() / 2, 4);
  for (int v = 0; v < q.rows(); ++v) {
    const Quaternion h = Quaternion::fromComplex(c[2 * v], c[2 * v + 1]);
    q.row(v) << h.w, h.x, h.y, h.z;
  }
  return q;
}

namespace {

// Edge of face f opposite corner c, oriented counter-clockwise: for corners (i, j, k), e_i = f_k - f_j.
Eigen::Vector3d oppositeEdge(const TriMesh& mesh, int f, int c) {
  const int a = mesh.F(f, (c + 1) % 3), b = mesh.F(f, (c + 2) % 3);
  return (mesh.V.row(b) - mesh.V.row(a)).transpose();
}

void addBlock(std::vector<Eigen::Triplet<double>>& t, int row, int col, const Quaternion& q) {
  const Eigen::Matrix4d m = q.leftMatrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      if (m(r, c) != 0.0) t.emplace_back(4 * row + r, 4 * col + c, m(r, c));
}

} // namespace

Eigen::SparseMatrix<double> diracReal(const TriMesh& mesh) {
  std::vector<Eigen::Triplet<double>> t;
  for (int f = 0; f < mesh.nFaces(); ++f) {
    const Eigen::Vector3d n = (mesh.V.row(mesh.F(f, 1)) - mesh.V.row(mesh.F(f, 0)))
                                  .cross(mesh.V.row(mesh.F(f, 2)) - mesh.V.row(mesh.F(f, 0)))
                                  .transpose();
    const double area = 0.5 * n.norm();
    for (int c = 0; c < 3; ++c)
      addBlock(t, f, mesh.F(f, c), Quaternion::imaginary(-oppositeEdge(mesh, f, c) / (2.0 * area)));
  }
  Eigen::SparseMatrix<double> D(4 * mesh.nFaces(), 4 * mesh.nVertices());
  D.setFromTriplets(t.begin(), t.end());
  return D;
}

Eigen::SparseMatrix<double> averagingReal(const TriMesh& mesh) {
  std::vector<Eigen::Triplet<double>> t;
  for (int f = 0; f < mesh.nFaces(); ++f)
    for (int c = 0; c < 3; ++c) addBlock(t, f, mesh.F(f, c), Quaternion::real(1.0 / 3.0));
  Eigen::SparseMatrix<double> B(4 * mesh.nFaces(), 4 * mesh.nVertices());
  B.setFromTriplets(t.begin(), t.end());
  return B;
}

Eigen::SparseMatrix<double> faceMassReal(const TriMesh& mesh) {
  std::vector<Eigen::Triplet<double>> t;
  for (int f = 0; f < mesh.nFaces(); ++f) {
    const Eigen::Vector3d n = (mesh.V.row(mesh.F(f, 1)) - mesh.V.row(mesh.F(f, 0)))
                                  .cross(mesh.V.row(mesh.F(f, 2)) - mesh.V.row(mesh.F(f, 0)))
                                  .transpose();
    addBlock(t, f, f, Quaternion::real(0.5 * n.norm()));
  }
  Eigen::SparseMatrix<double> M(4 * mesh.nFaces(), 4 * mesh.nFaces());
  M.setFromTriplets(t.begin(), t.end());
  return M;
}

DiracAssembler::DiracAssembler(const TriMesh& mesh) : nVertices_(mesh.nVertices()), F_(mesh.F) {
  const int nV = mesh.nVertices(), nF = mesh.nFaces();
  area_.resize(nF);
  e_.resize(3 * nF);
  for (int f = 0; f < nF; ++f) {
    for (int c = 0; c < 3; ++c) e_[3 * f + c] = oppositeEdge(mesh, f, c);
    area_[f] = 0.5 * e_[3 * f + 2].cross(-e_[3 * f + 1]).norm();
  }

  // Lower neighbours j < k of every vertex k, sorted: block (j, k) of the upper triangle.
  std::vector<std::vector<int>> lower(nV);
  for (int e = 0; e < mesh.nEdges(); ++e) lower[mesh.edges(e, 1)].push_back(mesh.edges(e, 0));
  for (auto& l : lower) std::sort(l.begin(), l.end());

  // Column 2k: rows 2j, 2j+1 per lower neighbour, then 2k. Column 2k+1: the same rows, then 2k+1 (the
  // diagonal quaternion block is real, so (2k, 2k+1) is structurally zero).
  const int n = 2 * nV;
  std::vector<int> outer(n + 1, 0);
  for (int k = 0; k < nV; ++k) {
    const int count = 2 * static_cast<int>(lower[k].size()) + 1;
    outer[2 * k + 1] = outer[2 * k] + count;
    outer[2 * k + 2] = outer[2 * k + 1] + count;
  }
  std::vector<int> inner(outer[n]);
  for (int k = 0; k < nV; ++k) {
    for (int col = 0; col < 2; ++col) {
      int p = outer[2 * k + col];
      for (int j : lower[k]) {
        inner[p++] = 2 * j;
        inner[p++] = 2 * j + 1;
      }
      inner[p++] = 2 * k + col;
    }
  }
  pattern_.resize(n, n);
  pattern_.resizeNonZeros(outer[n]);
  std::copy(outer.begin(), outer.end(), pattern_.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), pattern_.innerIndexPtr());
  std::fill(pattern_.valuePtr(), pattern_.valuePtr() + outer[n], cd(0.0, 0.0));

  auto position = [&](int j, int k) { // index of j in lower[k]
    const auto it = std::lower_bound(lower[k].begin(), lower[k].end(), j);
    SPIN_ASSERT(it != lower[k].end() && *it == j, "edge missing from the Dirac pattern");
    return static_cast<int>(it - lower[k].begin());
  };
  slots_.resize(nF);
  for (int f = 0; f < nF; ++f) {
    FaceSlots& s = slots_[f];
    for (int c = 0; c < 3; ++c) {
      const int v = mesh.F(f, c);
      s.diag[c][0] = outer[2 * v + 1] - 1;
      s.diag[c][1] = outer[2 * v + 2] - 1;
      int j = mesh.F(f, c), k = mesh.F(f, (c + 1) % 3);
      s.swapped[c] = j > k;
      if (s.swapped[c]) std::swap(j, k);
      const int p = position(j, k);
      s.pair[c][0] = outer[2 * k] + 2 * p;
      s.pair[c][1] = outer[2 * k + 1] + 2 * p;
    }
  }
}

void DiracAssembler::assemble(const Eigen::VectorXd& rhoPerFace, const Eigen::VectorXd& vertexScale,
                              DiracProduct product, ComplexMatrix& E) const {
  SPIN_ASSERT(rhoPerFace.size() == F_.rows() && vertexScale.size() == nVertices_, "size mismatch");
  SPIN_ASSERT(E.nonZeros() == pattern_.nonZeros(), "E must have the assembler's pattern");
  cd* val = E.valuePtr();
  std::fill(val, val + E.nonZeros(), cd(0.0, 0.0));
  for (int f = 0; f < F_.rows(); ++f) {
    const double area = area_[f];
    Quaternion a[3]; // the entries A_fc = -e_c / (2 area) - rho / 3 of row f of A = D - R
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d& e = e_[3 * f + c];
      const double s = -1.0 / (2.0 * area);
      a[c] = Quaternion(-rhoPerFace[f] / 3.0, s * e.x(), s * e.y(), s * e.z());
    }
    const FaceSlots& s = slots_[f];
    // Block (r, c) of the product for local corners r, c.
    auto block = [&](int r, int c) -> Quaternion {
      if (product == DiracProduct::AhMA)
        return (a[r].conj() * a[c]) * (area * vertexScale[F_(f, r)] * vertexScale[F_(f, c)]);
      return (a[c] + a[r].conj()) * (area / 6.0); // ((B^H M A)_rc + conj((B^H M A)_cr)) / 2
    };
    for (int c = 0; c < 3; ++c) {
      const Quaternion d = block(c, c); // real for both products
      val[s.diag[c][0]] += d.w;
      val[s.diag[c][1]] += d.w;
      const int r0 = c, c0 = (c + 1) % 3;
      const Quaternion q = s.swapped[c] ? block(c0, r0) : block(r0, c0);
      const cd p1 = q.p1(), p2 = q.p2();
      val[s.pair[c][0]] += p1;
      val[s.pair[c][0] + 1] += p2;
      val[s.pair[c][1]] += -std::conj(p2);
      val[s.pair[c][1] + 1] += std::conj(p1);
    }
  }
}

Eigen::VectorXcd hermitianProduct(const ComplexMatrix& upper, const Eigen::VectorXcd& x) {
  Eigen::VectorXcd y = Eigen::VectorXcd::Zero(x.size());
  const int* outer = upper.outerIndexPtr();
  const int* inner = upper.innerIndexPtr();
  const cd* val = upper.valuePtr();
  for (int col = 0; col < upper.outerSize(); ++col) {
    cd acc(0.0, 0.0);
    const cd xc = x[col];
    for (int p = outer[col]; p < outer[col + 1]; ++p) {
      const int row = inner[p];
      if (row == col) {
        acc += val[p] * xc;
      } else {
        y[row] += val[p] * xc;
        acc += std::conj(val[p]) * x[row];
      }
    }
    y[col] += acc;
  }
  return y;
}

Eigen::VectorXcd quaternionJ(const Eigen::VectorXcd& x) {
  Eigen::VectorXcd y(x.size());
  for (Eigen::Index v = 0; v + 1 < x.size(); v += 2) {
    y[v] = -std::conj(x[v + 1]);
    y[v + 1] = std::conj(x[v]);
  }
  return y;
}

} // namespace spin
