#include "spin/mesh/stand_in.h"

#include "spin/mesh/bvh.h"
#include "spin/mesh/decimate.h"
#include "spin/mesh/geometry.h"

#include <algorithm>
#include <limits>
#include <string>

namespace spin {

Eigen::VectorXd FaceTransfer::apply(const Eigen::VectorXd& perFineFace) const {
  const Eigen::Index nC = mappedArea.size();
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(nC);
  const Eigen::Index n = std::min<Eigen::Index>(perFineFace.size(), static_cast<Eigen::Index>(target.size()));
  for (Eigen::Index f = 0; f < n; ++f) sum[target[f]] += fineArea[f] * perFineFace[f];
  for (Eigen::Index t = 0; t < nC; ++t) {
    const int fb = fallback[t];
    sum[t] = mappedArea[t] > 0 ? sum[t] / mappedArea[t] : (fb >= 0 && fb < n ? perFineFace[fb] : 0.0);
  }
  return sum;
}

bool buildFaceTransfer(const TriMesh& fine, const Eigen::MatrixX3i& coarseF, const NearestCoarseFace& nearest,
                       const CancelToken& cancel, FaceTransfer& out) {
  const int nF = fine.nFaces(), nC = static_cast<int>(coarseF.rows());
  out.fineArea = faceAreas(fine.V, fine.F);
  out.target.resize(nF);
  out.mappedArea.setZero(nC);
  int hint = 0;
  for (int f = 0; f < nF; ++f) {
    if ((f & 4095) == 0 && cancel.cancelled()) return false;
    const Eigen::Vector3d c = (fine.V.row(fine.F(f, 0)) + fine.V.row(fine.F(f, 1)) + fine.V.row(fine.F(f, 2))) / 3.0;
    const int t = nearest(f, c, hint);
    out.target[f] = hint = t;
    out.mappedArea[t] += out.fineArea[f];
  }
  // A fine face at the first corner of each coarse face, for the coarse faces that no centroid is nearest to.
  std::vector<int> faceAtVertex(fine.nVertices(), -1);
  for (int f = 0; f < nF; ++f)
    for (int k = 0; k < 3; ++k)
      if (faceAtVertex[fine.F(f, k)] < 0) faceAtVertex[fine.F(f, k)] = f;
  out.fallback.resize(nC);
  for (int t = 0; t < nC; ++t) out.fallback[t] = faceAtVertex[coarseF(t, 0)];
  return true;
}

Status buildStandIn(const TriMesh& fine, int targetFaces, StandIn& out, const CancelToken& cancel,
                    const std::vector<int>* faceLabel) {
  const auto cancelled = [] { return Status::cancelled("the stand-in's build was cancelled"); };
  if (faceLabel && faceLabel->size() != static_cast<size_t>(fine.nFaces()))
    return Status::invalid("the face labels do not match the mesh");
  if (!fine.solvable()) return Status::invalid("a stand-in needs a surface that decimates (a manifold)");
  if (targetFaces < 4 || targetFaces >= fine.nFaces())
    return Status::invalid("a stand-in must have fewer faces than the mesh (" + std::to_string(fine.nFaces()) + ")");
  // The vertices on a UV seam or between two labels (materials) stay, so no coarse face crosses a seam (it would
  // stretch the texture across the atlas) or mixes two materials.
  const int nV0 = fine.nVertices();
  std::vector<char> pinned(nV0, 0);
  std::vector<int> firstFace(nV0, -1), firstCorner(nV0, -1);
  for (int f = 0; f < fine.nFaces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int v = fine.F(f, k);
      if (firstFace[v] < 0) {
        firstFace[v] = f, firstCorner[v] = k;
        continue;
      }
      const int g = firstFace[v], j = firstCorner[v];
      if (fine.hasUV && (fine.cornerUV(f, 2 * k) != fine.cornerUV(g, 2 * j) ||
                         fine.cornerUV(f, 2 * k + 1) != fine.cornerUV(g, 2 * j + 1)))
        pinned[v] = 1;
      if (faceLabel && (*faceLabel)[f] != (*faceLabel)[g]) pinned[v] = 1;
    }
  Decimation dec;
  if (const Status s = decimate(fine, targetFaces, dec, cancel, &pinned); !s.ok()) return s;
  // Seams, borders and boundaries everywhere (many small UV charts) can leave little to collapse: then the
  // stand-in would cost as much to draw as the mesh.
  if (dec.F.rows() > std::max<Eigen::Index>(2 * static_cast<Eigen::Index>(targetFaces), fine.nFaces() / 4))
    return Status::invalid("the mesh decimates to " + std::to_string(dec.F.rows()) +
                           " faces only (its UV seams, material borders and boundaries stay): no stand-in");
  StandIn in;
  in.F = dec.F;
  // Each fine face maps to the nearest coarse face of its own connected part (parts that touch or pass through
  // each other keep their own rho and materials): one BVH per part.
  const int nC = in.nFaces(), nParts = std::max(1, fine.nComponents);
  std::vector<int> faceAt(fine.nVertices(), -1);
  for (int f = 0; f < fine.nFaces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (faceAt[fine.F(f, k)] < 0) faceAt[fine.F(f, k)] = f;
  const auto partOf = [&](int fineFace) {
    return fine.faceComponent.size() == static_cast<size_t>(fine.nFaces()) ? fine.faceComponent[fineFace] : 0;
  };
  std::vector<std::vector<int>> partFaces(nParts); // coarse faces per part
  for (int t = 0; t < nC; ++t) partFaces[std::min(nParts - 1, std::max(0, partOf(faceAt[in.F(t, 0)])))].push_back(t);
  std::vector<TriangleBvh> bvhs(nParts);
  for (int c = 0; c < nParts; ++c) {
    if (partFaces[c].empty()) return Status::invalid("a part of the mesh has no face left in its stand-in");
    Eigen::MatrixX3i Fc(static_cast<Eigen::Index>(partFaces[c].size()), 3);
    for (size_t i = 0; i < partFaces[c].size(); ++i) Fc.row(static_cast<Eigen::Index>(i)) = in.F.row(partFaces[c][i]);
    bvhs[c] = TriangleBvh(fine.V, Fc);
  }
  std::vector<int> localOf(nC, 0); // a coarse face's number in its part's BVH
  for (int c = 0; c < nParts; ++c)
    for (size_t i = 0; i < partFaces[c].size(); ++i) localOf[partFaces[c][i]] = static_cast<int>(i);
  const NearestCoarseFace nearest = [&](int f, const Eigen::Vector3d& centroid, int hint) {
    const int c = std::min(nParts - 1, std::max(0, partOf(f)));
    const int local = hint >= 0 && hint < nC && partOf(faceAt[in.F(hint, 0)]) == c ? localOf[hint] : -1;
    return partFaces[c][bvhs[c].nearest(centroid, local).face];
  };
  if (!buildFaceTransfer(fine, in.F, nearest, cancel, in.transfer)) return cancelled();

  // The fine faces around each vertex (compressed rows), for the corners' UVs.
  const int nV = fine.nVertices(), nF = fine.nFaces();
  std::vector<int> start(nV + 1, 0), around(3 * static_cast<size_t>(nF));
  for (int f = 0; f < nF; ++f)
    for (int k = 0; k < 3; ++k) ++start[fine.F(f, k) + 1];
  for (int v = 0; v < nV; ++v) start[v + 1] += start[v];
  std::vector<int> at(start.begin(), start.end() - 1);
  for (int f = 0; f < nF; ++f)
    for (int k = 0; k < 3; ++k) around[at[fine.F(f, k)]++] = f;
  const auto centroid = [&](const Eigen::MatrixX3i& F, int f) -> Eigen::Vector3d {
    return (fine.V.row(F(f, 0)) + fine.V.row(F(f, 1)) + fine.V.row(F(f, 2))).transpose() / 3.0;
  };

  // Each coarse face's material is the one of the fine face mapped to it nearest its centroid.
  in.fineFace.assign(nC, -1);
  std::vector<double> closest(nC, std::numeric_limits<double>::infinity());
  for (int f = 0; f < nF; ++f) {
    const int t = in.transfer.target[f];
    const double d = (centroid(fine.F, f) - centroid(in.F, t)).squaredNorm();
    if (d < closest[t]) closest[t] = d, in.fineFace[t] = f;
  }
  if (fine.hasUV) in.cornerUV.setZero(nC, 6);
  for (int t = 0; t < nC; ++t) {
    if ((t & 4095) == 0 && cancel.cancelled()) return cancelled();
    const Eigen::Vector3d c = centroid(in.F, t);
    for (int k = 0; k < 3; ++k) {
      const int v = in.F(t, k);
      int best = -1;
      double bestD = std::numeric_limits<double>::infinity();
      for (int i = start[v]; i < start[v + 1]; ++i) {
        const double d = (centroid(fine.F, around[i]) - c).squaredNorm();
        if (d < bestD) bestD = d, best = around[i];
      }
      if (best < 0) continue; // cannot happen: every coarse vertex is a corner of a fine face
      if (k == 0 && in.fineFace[t] < 0) in.fineFace[t] = best; // where no fine face maps to t
      if (fine.hasUV)
        for (int j = 0; j < 3; ++j)
          if (fine.F(best, j) == v)
            in.cornerUV(t, 2 * k) = fine.cornerUV(best, 2 * j),
                               in.cornerUV(t, 2 * k + 1) = fine.cornerUV(best, 2 * j + 1);
    }
  }
  out = std::move(in);
  return Status::success();
}

} // namespace spin
