#pragma once
// What the PLY and glTF writers share: the model's arrays checked before anything is written. Not a public header.

#include "spin/base/status.h"
#include "spin/mesh/obj_model.h"

#include <Eigen/Core>
#include <string>
#include <vector>

namespace spin::meshwrite {

inline Status checkModel(const std::string& path, const ObjModel& m, const std::vector<Eigen::Vector3d>& positions) {
  const auto bad = [&](const std::string& what) { return Status::invalid(path + ": inconsistent model: " + what); };
  const std::size_t nC = m.cornerV.size();
  const int nP = m.nPolygons();
  if (positions.size() != m.positions.size()) return bad("one position per model vertex expected");
  if (m.polyStart.empty() || m.polyStart.front() != 0 || static_cast<std::size_t>(m.polyStart.back()) != nC)
    return bad("polyStart does not span the corners");
  for (int p = 0; p < nP; ++p)
    if (m.polyStart[p + 1] < m.polyStart[p]) return bad("polyStart is not increasing");
  if (!m.cornerVT.empty() && m.cornerVT.size() != nC) return bad("cornerVT size");
  if (!m.polyMaterial.empty() && m.polyMaterial.size() != static_cast<std::size_t>(nP)) return bad("polyMaterial size");
  const int nV = static_cast<int>(positions.size()), nVT = static_cast<int>(m.texcoords.size());
  for (std::size_t c = 0; c < nC; ++c) {
    if (m.cornerV[c] < 0 || m.cornerV[c] >= nV) return bad("a corner's vertex index is out of range");
    if (!m.cornerVT.empty() && (m.cornerVT[c] < -1 || m.cornerVT[c] >= nVT))
      return bad("a texture index is out of range");
  }
  for (int mat : m.polyMaterial)
    if (mat < -1 || mat >= static_cast<int>(m.materialNames.size())) return bad("a material index is out of range");
  for (std::size_t i = 0; i < positions.size(); ++i)
    if (!positions[i].allFinite())
      return Status::invalid(path + ": vertex " + std::to_string(i + 1) + " is not finite");
  return Status::success();
}

// The model's diffuse texture of material k ("" when none or out of range).
inline std::string textureOf(const ObjModel& m, int k) {
  return k >= 0 && k < static_cast<int>(m.diffuseTextures.size()) ? m.diffuseTextures[static_cast<std::size_t>(k)] : "";
}

} // namespace spin::meshwrite
