#include "spin/io/demo_assets.h"

#include "spin/base/atomic_write.h"
#include "spin/io/obj_io.h"
#include "spin/mesh/primitives.h"

#include <array>
#include <cmath>
#include <filesystem>
#include <vector>

namespace spin {

namespace {

// The faces of the northern hemisphere (y > 0; the atlas' seam is on the equator, so the cut is an edge loop) and
// only the vertices and texture coordinates they use: an open, textured disc for boundary editing.
ObjModel northernHemisphere(const ObjModel& sphere) {
  ObjModel cap;
  cap.mtllibs = sphere.mtllibs;
  cap.materialNames = sphere.materialNames;
  std::vector<int> newV(sphere.positions.size(), -1), newVT(sphere.texcoords.size(), -1);
  for (int p = 0; p < sphere.nPolygons(); ++p) {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    const int first = sphere.polyStart[p], end = sphere.polyStart[p + 1];
    for (int c = first; c < end; ++c) centroid += sphere.positions[sphere.cornerV[c]];
    if (centroid.y() <= 0) continue;
    for (int c = first; c < end; ++c) {
      int& v = newV[sphere.cornerV[c]];
      if (v < 0)
        v = static_cast<int>(cap.positions.size()), cap.positions.push_back(sphere.positions[sphere.cornerV[c]]);
      int vt = -1;
      if (sphere.cornerVT[c] >= 0) {
        int& t = newVT[sphere.cornerVT[c]];
        if (t < 0)
          t = static_cast<int>(cap.texcoords.size()), cap.texcoords.push_back(sphere.texcoords[sphere.cornerVT[c]]);
        vt = t;
      }
      cap.cornerV.push_back(v);
      cap.cornerVT.push_back(vt);
      cap.cornerVN.push_back(-1);
    }
    cap.polyStart.push_back(static_cast<int>(cap.cornerV.size()));
    cap.polyMaterial.push_back(sphere.polyMaterial[p]);
    cap.polyLine.push_back(0);
  }
  return cap;
}

} // namespace

Status writeDemoAssets(const std::string& folder, int N) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) return Status::fail(StatusCode::IoError, folder + ": cannot create folder (" + ec.message() + ")");
  const ObjModel model = texturedSphere(N, "demo.mtl", "demo");
  Status s = writeObj(folder + "/demo.obj", model, model.positions);
  if (!s.ok()) return s;
  const ObjModel cap = northernHemisphere(model);
  s = writeObj(folder + "/demo_cap.obj", cap, cap.positions);
  if (!s.ok()) return s;
  s = writeTextAtomically(folder + "/demo.mtl", "# SpinPaint demo material (spinpaint-cli generate demo)\n"
                                                "newmtl demo\nKa 0 0 0\nKd 1 1 1\nKs 0 0 0\n"
                                                "map_Kd demo_texture.png\n");
  if (!s.ok()) return s;
  const int cell = 768, w = 2 * cell, h = 2 * cell; // two discs in the lower half; the top half is unused
  std::vector<unsigned char> rgb(static_cast<size_t>(w) * h * 3);
  GrayImage rho;
  rho.width = w / 2;
  rho.height = h / 2;
  rho.values.assign(static_cast<size_t>(rho.width) * rho.height, 0.5);
  // Bumps of rho at 14 points spread over the sphere (a Fibonacci lattice): raised and lowered in turn.
  std::vector<std::array<double, 5>> bumps;
  for (int i = 0; i < 14; ++i) {
    const double y = 1.0 - (i + 0.5) / 7.0, r = std::sqrt(1.0 - y * y), phi = i * M_PI * (3.0 - std::sqrt(5.0));
    bumps.push_back({r * std::cos(phi), y, r * std::sin(phi), i % 2 ? -0.25 : 0.38, 0.12});
  }
  auto rhoGray = [&](const Eigen::Vector3d& d) {
    double g = 0.5;
    for (const auto& b : bumps) {
      const double angle =
          std::acos(std::max(-1.0, std::min(1.0, d.dot(Eigen::Vector3d(b[0], b[1], b[2]).normalized()))));
      g += b[3] * std::exp(-angle * angle / (2 * b[4] * b[4]));
    }
    return g;
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      Eigen::Vector3d d;
      const double u = (x + 0.5) / w, v = 1.0 - (y + 0.5) / h; // PNG rows run top to bottom
      stereographicAtlasDirection(u, v, d);
      // A graticule: hue by longitude, bands by latitude, white lines every 15 degrees (+Y is north).
      const double lon = std::atan2(d.x(), d.z()), lat = std::asin(std::max(-1.0, std::min(1.0, d.y())));
      const double hue = (lon + M_PI) / (2 * M_PI);
      double r = 0.5 + 0.38 * std::cos(2 * M_PI * (hue - 0.0)), g = 0.5 + 0.38 * std::cos(2 * M_PI * (hue - 1.0 / 3));
      double b = 0.5 + 0.38 * std::cos(2 * M_PI * (hue - 2.0 / 3));
      const double band = 0.82 + 0.18 * (static_cast<int>(std::floor(lat / (M_PI / 12) + 12)) % 2);
      const double step = M_PI / 12, pixel = M_PI / (2 * cell) * 1.5;
      const double dLat = std::abs(std::remainder(lat, step)),
                   dLon = std::abs(std::remainder(lon, step)) * std::cos(lat);
      const double line = std::max(0.0, 1.0 - std::min(dLat, dLon) / pixel);
      unsigned char* p = &rgb[(static_cast<size_t>(y) * w + x) * 3];
      const double c[3] = {r * band, g * band, b * band};
      for (int k = 0; k < 3; ++k)
        p[k] = static_cast<unsigned char>(std::lround(255 * (c[k] * (1 - line) + 0.97 * line)));
    }
  s = writeRgbPng(folder + "/demo_texture.png", w, h, rgb);
  if (!s.ok()) return s;
  for (int y = 0; y < rho.height; ++y) // GrayImage rows count from the bottom, like v
    for (int x = 0; x < rho.width; ++x) {
      Eigen::Vector3d d;
      stereographicAtlasDirection((x + 0.5) / rho.width, (y + 0.5) / rho.height, d);
      rho.values[static_cast<size_t>(y) * rho.width + x] = rhoGray(d);
    }
  return writeGrayPng(folder + "/demo_rho.png", rho);
}

GrayImage bumpsImage(int resolution) {
  // A demo rho image: gray 0.5 (no change) with raised and lowered smooth bumps away from the poles.
  GrayImage img;
  img.width = img.height = resolution;
  img.values.assign(static_cast<size_t>(img.width) * img.height, 0.5);
  const double bumps[][4] = {{0.12, 0.55, 0.06, 0.45}, {0.37, 0.42, 0.05, -0.35}, {0.62, 0.6, 0.07, 0.4},
                             {0.87, 0.45, 0.05, 0.35}, {0.5, 0.3, 0.04, -0.3},    {0.25, 0.7, 0.04, 0.3}};
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const double u = (x + 0.5) / img.width, v = (y + 0.5) / img.height;
      double g = 0.5;
      for (const auto& b : bumps) {
        const double du = std::min(std::abs(u - b[0]), 1.0 - std::abs(u - b[0])) * 2.0; // longitude wraps
        g += b[3] * std::exp(-(du * du + (v - b[1]) * (v - b[1])) / (2 * b[2] * b[2]));
      }
      img.values[static_cast<size_t>(y) * img.width + x] = g;
    }
  return img;
}

} // namespace spin
