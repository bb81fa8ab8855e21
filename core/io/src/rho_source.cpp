#include "spin/io/rho_source.h"

#include "spin/base/atomic_write.h"
#include "spin/base/file_read.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace spin {

Status rhoFromImage(const TriMesh& mesh, const GrayImage& image, double scale, Eigen::VectorXd& rhoPerFace) {
  if (!mesh.hasUV)
    return Status::invalid("the mesh has no texture coordinates (vt on every face corner), so a rho image cannot be "
                           "mapped onto it: give rho per face with --rho-file or --rho-const");
  if (image.width <= 0 || image.height <= 0) return Status::invalid("the rho image is empty");
  if (!std::isfinite(scale)) return Status::invalid("the rho scale is not finite");
  Eigen::VectorXd rho(mesh.nFaces());
  for (int f = 0; f < mesh.nFaces(); ++f) {
    double sum = 0;
    for (int c = 0; c < 3; ++c) {
      const double u = mesh.cornerUV(f, 2 * c), v = mesh.cornerUV(f, 2 * c + 1);
      sum += image.sampleBilinear(u * image.width, v * image.height);
    }
    rho[f] = (2.0 * (sum / 3.0) - 1.0) * scale;
  }
  rhoPerFace = std::move(rho);
  return Status::success();
}

Status rhoToImage(const TriMesh& mesh, const Eigen::VectorXd& rho, double scale, int width, int height, GrayImage& out,
                  int pad) {
  if (!mesh.hasUV) return Status::invalid("the mesh has no texture coordinates, so rho cannot be written as an image");
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    return Status::invalid("the rho image size must be between 1 and 16384 pixels a side");
  if (!std::isfinite(scale) || scale == 0) return Status::invalid("the rho scale must be a finite number other than 0");
  if (rho.size() != mesh.nFaces()) return Status::invalid("rho does not have one value per face");
  const size_t n = static_cast<size_t>(width) * height;
  std::vector<double> value(n, 0.0);
  std::vector<int> owner(n, -1); // the face that covers the pixel
  for (int f = 0; f < mesh.nFaces(); ++f) {
    // The UV triangle in pixel coordinates; pixels whose point (x, y) it covers (edges included).
    double px[3], py[3];
    for (int c = 0; c < 3; ++c) px[c] = mesh.cornerUV(f, 2 * c) * width, py[c] = mesh.cornerUV(f, 2 * c + 1) * height;
    const double area = (px[1] - px[0]) * (py[2] - py[0]) - (px[2] - px[0]) * (py[1] - py[0]);
    if (!(std::abs(area) > 1e-300)) continue;
    const int x0 = std::max(0, static_cast<int>(std::ceil(std::min({px[0], px[1], px[2]}))));
    const int x1 = std::min(width - 1, static_cast<int>(std::floor(std::max({px[0], px[1], px[2]}))));
    const int y0 = std::max(0, static_cast<int>(std::ceil(std::min({py[0], py[1], py[2]}))));
    const int y1 = std::min(height - 1, static_cast<int>(std::floor(std::max({py[0], py[1], py[2]}))));
    const double g = std::min(1.0, std::max(0.0, 0.5 * (rho[f] / scale + 1.0)));
    const double eps = -1e-9 * std::abs(area);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double w0 = (px[1] - x) * (py[2] - y) - (px[2] - x) * (py[1] - y);
        const double w1 = (px[2] - x) * (py[0] - y) - (px[0] - x) * (py[2] - y);
        const double w2 = (px[0] - x) * (py[1] - y) - (px[1] - x) * (py[0] - y);
        const bool inside = area > 0 ? (w0 >= eps && w1 >= eps && w2 >= eps) : (w0 <= -eps && w1 <= -eps && w2 <= -eps);
        if (!inside) continue;
        const size_t i = static_cast<size_t>(y) * width + x;
        value[i] = g;
        owner[i] = f;
      }
  }
  // Pad: uncovered pixels take a covered neighbour's value, one ring per pass.
  std::vector<int> next = owner;
  std::vector<double> nextValue = value;
  for (int pass = 0; pass < pad; ++pass) {
    bool grew = false;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        const size_t i = static_cast<size_t>(y) * width + x;
        if (owner[i] >= 0) continue;
        for (const auto& [dx, dy] : {std::pair{-1, 0}, std::pair{1, 0}, std::pair{0, -1}, std::pair{0, 1}}) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
          const size_t j = static_cast<size_t>(ny) * width + nx;
          if (owner[j] < 0) continue;
          next[i] = owner[j];
          nextValue[i] = value[j];
          grew = true;
          break;
        }
      }
    owner = next;
    value = nextValue;
    if (!grew) break;
  }
  for (size_t i = 0; i < n; ++i)
    if (owner[i] < 0) value[i] = 0.5; // rho = 0
  out.width = width;
  out.height = height;
  out.values = std::move(value);
  return Status::success();
}

Status rhoFromFile(const std::string& path, int nFaces, Eigen::VectorXd& rhoPerFace) {
  std::string text;
  if (Status s = readFileBounded(path, kMaxRhoFileBytes, text, "rho file"); !s.ok()) return s;
  std::vector<double> values;
  std::string line;
  int lineNo = 0;
  for (std::size_t pos = 0; nextLine(text, pos, line);) {
    ++lineNo;
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const char* begin = line.c_str() + first;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(begin, &end);
    const bool rest = std::string(end).find_first_not_of(" \t\r") != std::string::npos;
    // (ERANGE with a finite value is an underflow: a subnormal, as writeRhoFile writes them, reads back exactly.)
    if (end == begin || rest || !std::isfinite(v))
      return Status::invalid(path + ":" + std::to_string(lineNo) + ": not a finite number: '" + cutForMessage(line) +
                             "'");
    if (static_cast<int>(values.size()) == nFaces) // never more values held than the mesh has faces
      return Status::invalid(path + ":" + std::to_string(lineNo) + ": more values than the mesh's " +
                             std::to_string(nFaces) + " faces (one value per triangle, in file order)");
    values.push_back(v);
  }
  if (static_cast<int>(values.size()) != nFaces)
    return Status::invalid(path + ": has " + std::to_string(values.size()) + " values but the mesh has " +
                           std::to_string(nFaces) + " faces (one value per triangle, in file order)");
  rhoPerFace = Eigen::Map<Eigen::VectorXd>(values.data(), nFaces);
  return Status::success();
}

Status writeRhoFile(const std::string& path, const Eigen::VectorXd& rhoPerFace) {
  std::string text;
  char buf[64];
  for (int f = 0; f < rhoPerFace.size(); ++f) {
    std::snprintf(buf, sizeof buf, "%.17g\n", rhoPerFace[f]);
    text += buf;
  }
  return writeTextAtomically(path, text);
}

Eigen::VectorXd displacementFromImage(const TriMesh& mesh, const GrayImage& image, double amplitude) {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(mesh.nVertices()), count = g;
  if (!mesh.hasUV || image.width <= 0 || image.height <= 0) return g;
  for (int f = 0; f < mesh.nFaces(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int v = mesh.F(f, c);
      g[v] += image.sampleBilinear(mesh.cornerUV(f, 2 * c) * image.width, mesh.cornerUV(f, 2 * c + 1) * image.height);
      count[v] += 1;
    }
  for (int v = 0; v < mesh.nVertices(); ++v) g[v] = count[v] > 0 ? amplitude * (g[v] / count[v]) : 0.0;
  return g;
}

} // namespace spin
