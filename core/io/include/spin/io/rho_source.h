#pragma once
// Where the change of mean-curvature half-density rho (one value per face, paper Sec. 5.3) comes from: an image
// through the texture coordinates (image.h reads and writes the images), a file of values, and back.

#include "spin/base/status.h"
#include "spin/io/image.h"
#include "spin/mesh/tri_mesh.h"

#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace spin {

/// SpinXForm's mapping: rho per face = mean of three bilinear samples, one at each corner's texture coordinate
/// (u, v) at pixel coordinates (u w, v h); gray g maps to rho = (2g - 1) * scale (scale 5 in SpinXForm).
/// @return InvalidInput when the mesh has no texture coordinates.
Status rhoFromImage(const TriMesh& mesh, const GrayImage& image, double scale, Eigen::VectorXd& rhoPerFace);

/// The inverse of rhoFromImage: rho per face painted into a width x height image through the UVs, gray
/// g = (rho / scale + 1) / 2 (clamped to [0, 1]). Pixel (x, y) stands for UV (x / width, y / height), the point
/// rhoFromImage samples; it takes the value of the face whose UV triangle covers it, and pixels no face covers
/// take the nearest covered pixel's value (up to `pad` pixels away, beyond that rho = 0), so bilinear samples at
/// the UV seams read the faces' own values. @return InvalidInput without UVs or for a bad size or scale.
Status rhoToImage(const TriMesh& mesh, const Eigen::VectorXd& rhoPerFace, double scale, int width, int height,
                  GrayImage& out, int pad = 4);

/// A displacement per vertex from a grayscale image through the UVs: g = amplitude * gray, the bilinear samples
/// at a vertex's corners averaged (conformal bumps, Sec. 7.1). Needs texture coordinates (zeros without them).
Eigen::VectorXd displacementFromImage(const TriMesh& mesh, const GrayImage& image, double amplitude);

/// The largest rho file read (readFileBounded's checks: a regular file, never a FIFO or a device).
constexpr std::uint64_t kMaxRhoFileBytes = std::uint64_t(1) << 30;

/// One value per line (blank lines and lines starting with '#' skipped); exactly #F values. A path that is not a
/// readable regular file of at most kMaxRhoFileBytes is an error naming the path.
Status rhoFromFile(const std::string& path, int nFaces, Eigen::VectorXd& rhoPerFace);

/// Writes one value per line (%.17g), atomically.
Status writeRhoFile(const std::string& path, const Eigen::VectorXd& rhoPerFace);

} // namespace spin
