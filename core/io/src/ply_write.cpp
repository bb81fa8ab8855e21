// PLY writing: binary little endian, every model vertex in order (positions as double, exact), polygons as they
// are, UVs per vertex (s t) when every corner of a vertex has the same one, else per face (texcoord, as MeshLab
// writes it), a single texture named by "comment TextureFile", and per face rho and Q with optional vertex colours.

#include "spin/base/atomic_write.h"
#include "spin/io/mesh_io.h"

#include "mesh_write_util.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

namespace spin {

namespace fs = std::filesystem;

namespace {

template <class T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T)); // SpinPaint runs on little-endian machines only (x86-64, arm64)
  out.append(b, sizeof(T));
}

// Blue (low) - white - red (high).
std::array<unsigned char, 3> colorOf(double t) {
  t = std::clamp(std::isfinite(t) ? t : 0.5, 0.0, 1.0);
  const auto c = [](double x) { return static_cast<unsigned char>(std::lround(255 * std::clamp(x, 0.0, 1.0))); };
  if (t < 0.5) return {c(2 * t), c(2 * t), 255};
  return {255, c(2 - 2 * t), c(2 - 2 * t)};
}

} // namespace

Status writePly(const std::string& path, const ObjModel& model, const std::vector<Eigen::Vector3d>& positions,
                const MeshWriteExtras& extras) {
  if (Status s = meshwrite::checkModel(path, model, positions); !s.ok()) return s;
  const int nP = model.nPolygons();
  const std::size_t nV = positions.size();
  if (!extras.rho.empty() && extras.rho.size() != static_cast<std::size_t>(nP))
    return Status::invalid(path + ": one rho per polygon expected");
  if (!extras.qc.empty() && extras.qc.size() != static_cast<std::size_t>(nP))
    return Status::invalid(path + ": one Q per polygon expected");
  const bool uv = model.hasTexcoords();
  // Per-vertex UVs when each vertex has one UV at all its corners.
  std::vector<int> vertexUV(nV, -1);
  bool perVertex = uv;
  for (std::size_t c = 0; uv && c < model.cornerV.size() && perVertex; ++c) {
    int& t = vertexUV[static_cast<std::size_t>(model.cornerV[c])];
    const int mine = model.cornerVT[c];
    if (t < 0)
      t = mine;
    else if (t != mine &&
             model.texcoords[static_cast<std::size_t>(t)] != model.texcoords[static_cast<std::size_t>(mine)])
      perVertex = false;
  }
  const bool perFace = uv && !perVertex;
  int maxCorners = 0;
  for (int p = 0; p < nP; ++p) maxCorners = std::max(maxCorners, model.polyStart[p + 1] - model.polyStart[p]);
  const bool bigList = maxCorners > 127; // a texcoord list holds 2 per corner

  // Colours: the mean of the chosen value over each vertex's faces, through the map over their range.
  const std::vector<double>* by = extras.colorBy == MeshWriteExtras::ColorBy::Rho ? &extras.rho
                                  : extras.colorBy == MeshWriteExtras::ColorBy::Q ? &extras.qc
                                                                                  : nullptr;
  if (by && by->empty()) by = nullptr;
  std::vector<double> vertexValue;
  double lo = 0, hi = 1;
  if (by) {
    std::vector<double> sum(nV, 0.0), n(nV, 0.0);
    for (int p = 0; p < nP; ++p)
      for (int c = model.polyStart[p]; c < model.polyStart[p + 1]; ++c) {
        sum[static_cast<std::size_t>(model.cornerV[static_cast<std::size_t>(c)])] += (*by)[static_cast<std::size_t>(p)];
        n[static_cast<std::size_t>(model.cornerV[static_cast<std::size_t>(c)])] += 1;
      }
    vertexValue.resize(nV);
    for (std::size_t v = 0; v < nV; ++v) vertexValue[v] = n[v] > 0 ? sum[v] / n[v] : 0.0;
    const auto [mn, mx] = std::minmax_element(by->begin(), by->end());
    if (extras.colorBy == MeshWriteExtras::ColorBy::Rho) { // symmetric about 0: white is "no change"
      const double m = std::max(std::abs(*mn), std::abs(*mx));
      lo = -m, hi = m;
    } else {
      lo = *mn, hi = *mx;
    }
    if (!(hi > lo)) hi = lo + 1;
  }

  std::string texture;
  for (int k = 0; k < static_cast<int>(model.materialNames.size()) && texture.empty(); ++k) {
    const std::string t = meshwrite::textureOf(model, k);
    if (t.empty()) continue;
    std::error_code ec;
    const fs::path rel = fs::relative(fs::absolute(t), fs::absolute(fs::path(path)).parent_path(), ec);
    texture = ec || rel.empty() ? fs::absolute(t).string() : rel.string();
  }

  std::string h = "ply\nformat binary_little_endian 1.0\ncomment written by SpinPaint\n";
  if (!texture.empty() && texture.find('\n') == std::string::npos) h += "comment TextureFile " + texture + "\n";
  h += "element vertex " + std::to_string(nV) + "\nproperty double x\nproperty double y\nproperty double z\n";
  if (perVertex) h += "property double s\nproperty double t\n";
  if (by) h += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  h += "element face " + std::to_string(nP) + "\n";
  h += bigList ? "property list int int vertex_indices\n" : "property list uchar int vertex_indices\n";
  if (perFace) h += bigList ? "property list int double texcoord\n" : "property list uchar double texcoord\n";
  if (!extras.rho.empty()) h += "property double rho\n";
  if (!extras.qc.empty()) h += "property double Q\n";
  h += "end_header\n";

  std::string b = h;
  b.reserve(h.size() + nV * 51 + model.cornerV.size() * 20 + static_cast<std::size_t>(nP) * 20);
  for (std::size_t v = 0; v < nV; ++v) {
    for (int c = 0; c < 3; ++c) put<double>(b, positions[v][c]);
    if (perVertex) {
      const Eigen::Vector2d t =
          vertexUV[v] >= 0 ? model.texcoords[static_cast<std::size_t>(vertexUV[v])] : Eigen::Vector2d(0, 0);
      put<double>(b, t.x());
      put<double>(b, t.y());
    }
    if (by)
      for (unsigned char ch : colorOf((vertexValue[v] - lo) / (hi - lo))) put<unsigned char>(b, ch);
  }
  for (int p = 0; p < nP; ++p) {
    const int s = model.polyStart[p], n = model.polyStart[p + 1] - s;
    bigList ? put<std::int32_t>(b, n) : put<unsigned char>(b, static_cast<unsigned char>(n));
    for (int c = s; c < s + n; ++c) put<std::int32_t>(b, model.cornerV[static_cast<std::size_t>(c)]);
    if (perFace) {
      bigList ? put<std::int32_t>(b, 2 * n) : put<unsigned char>(b, static_cast<unsigned char>(2 * n));
      for (int c = s; c < s + n; ++c) {
        const Eigen::Vector2d& t =
            model.texcoords[static_cast<std::size_t>(model.cornerVT[static_cast<std::size_t>(c)])];
        put<double>(b, t.x());
        put<double>(b, t.y());
      }
    }
    if (!extras.rho.empty()) put<double>(b, extras.rho[static_cast<std::size_t>(p)]);
    if (!extras.qc.empty()) put<double>(b, extras.qc[static_cast<std::size_t>(p)]);
  }
  return writeBytesAtomically(path, b);
}

} // namespace spin
