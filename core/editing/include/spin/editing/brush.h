#pragma once
// Painting rho (paper Sec. 7.1): brushing rho per face with a falloff over distance on the surface, at the point
// picked under the cursor (raycast.h). Pure data: no GL, testable without a window.

#include "spin/mesh/raycast.h"
#include "spin/mesh/tri_mesh.h"

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace spin {

/// Raise/Lower add or remove rho; Smooth and Sharpen apply the heat low-pass / the unsharp mask (rho_filters.h)
/// locally, on the faces under the brush, for a diffusion radius of a quarter of the brush's; Erase goes towards
/// 0, Set towards `value`. Mask and Unmask paint a per-face mask in [0, 1] towards 1 / 0 (the vector passed in
/// is then the mask, not rho).
enum class BrushMode { Raise, Lower, Smooth, Erase, Set, Sharpen, Mask, Unmask };
const char* brushModeName(BrushMode mode);
bool parseBrushMode(const std::string& name, BrushMode& out);
enum class Falloff { Smooth, Linear, Constant, Sharp };

struct Brush {
  BrushMode mode = BrushMode::Raise;
  Falloff falloff = Falloff::Smooth;
  double radius = 0.1;                    // in the mesh's units, on the original surface
  double strength = 0.5;                  // rho units per dab for Raise/Lower; a fraction in [0, 1] for the other modes
  double value = 0.0;                     // the target of Set
  bool mirror[3] = {false, false, false}; // also paint the mirror images across the planes x = 0, y = 0, z = 0
  double spacing = 0.25;                  // distance between the dabs of a stroke, as a fraction of the radius (> 0)
};

/// Places the dabs of a stroke at even spacing along the path of cursor samples (on the original surface), the
/// way a paint program spaces its stamps: the first sample gets a dab, then one every `step` of path length, so
/// a fast drag leaves no gaps and a slow one does not pile dabs onto one spot.
class StrokeSpacer {
public:
  void reset() { started_ = false, carried_ = 0; }
  /// @return the dab centres for the next sample p (possibly none), step > 0.
  std::vector<Eigen::Vector3d> next(const Eigen::Vector3d& p, double step);

private:
  bool started_ = false;
  Eigen::Vector3d last_ = Eigen::Vector3d::Zero(); // the previous sample
  double carried_ = 0;                             // path length since the last dab
};

/// Falloff weight at distance fraction s = d / radius in [0, 1] (1 at the centre, 0 at the rim except Constant).
double falloffWeight(Falloff falloff, double s);

/// Brushes rho on one mesh: face adjacency, centroids and areas are computed once.
class BrushPainter {
public:
  explicit BrushPainter(const TriMesh& mesh);

  /// One dab centred at the point of `hit` mapped to the original surface (so a hit on the deformed surface
  /// paints the same faces). The region grows from the hit face across shared edges while face centroids are
  /// within the radius, so it follows the surface and never jumps to a nearby separate sheet.
  /// @return the faces whose rho changed
  /// With brush.mirror set, the dab is repeated at the mirror images of the centre (in the original frame),
  /// starting from the face nearest to each image (the mirror map is computed once per mesh, on first use).
  std::vector<int> dab(const SurfaceHit& hit, const Brush& brush, Eigen::VectorXd& rhoPerFace) const;
  /// The same dab centred at a point of (or near) the original surface, growing from seedFace (-1: the face
  /// nearest to the centre): the dabs a StrokeSpacer places between two cursor samples.
  std::vector<int> dabAt(const Eigen::Vector3d& centre, int seedFace, const Brush& brush,
                         Eigen::VectorXd& rhoPerFace) const;
  /// The point of `hit` on the original surface (through its barycentric coordinates).
  Eigen::Vector3d originalPoint(const SurfaceHit& hit) const;

  /// The face whose centroid is nearest to p (a uniform grid over the centroids).
  int nearestFace(const Eigen::Vector3d& p) const;
  /// What the last dabAt examined: faces reached or compared and grid cells searched. A dab must cost its region,
  /// not the mesh (tests compare it across mesh sizes; time is measured in the benchmarks).
  std::size_t lastDabWork() const { return work_; }
  /// The bytes the painter holds (adjacency, centroids, the grid, the scratch): grows like the mesh, not faster.
  std::size_t memoryBytes() const;
  /// The point of the original surface closest to p among the face nearest by centroid and its neighbours
  /// (exact for points on or near the surface; scripted strokes are snapped with it). @param face set to its face
  Eigen::Vector3d snap(const Eigen::Vector3d& p, int* face = nullptr) const;

private:
  // One dab: the new values of the region's faces, computed from rho as it is (applied by the caller).
  void grow(int seedFace, const Eigen::Vector3d& centre, const Brush& brush, const Eigen::VectorXd& rho,
            std::vector<std::pair<int, double>>& updates) const;
  void buildGrid();
  // The low-pass of rho on the region (heat diffusion for time t, the faces around it held at their values).
  void regionLowPass(const Eigen::VectorXd& rho, double t, std::vector<double>& out) const;
  const TriMesh& mesh_;
  std::vector<std::vector<int>> adjacent_;          // faces sharing an edge
  std::vector<std::vector<double>> adjacentWeight_; // their flux weights |e| / |c_i - c_j| (rho_filters.h)
  Eigen::MatrixX3d centroid_;
  Eigen::VectorXd area_;
  // A uniform grid of face centroids for nearestFace, stored sparsely: the faces sorted by their cell's key
  // (12 bytes a face, whatever the grid's extent; built with the painter, so a dab never builds it).
  double cell_ = 0;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  std::vector<std::uint64_t> cellKey_; // ascending
  std::vector<int> cellFace_;          // the face of each key
  // Scratch of dabAt, kept so a dab costs its region, not the mesh: visit stamps per face.
  mutable std::vector<unsigned> stamp_;
  mutable unsigned currentStamp_ = 0;
  mutable std::vector<int> region_;
  mutable std::vector<int> local_; // face -> index in region_ (valid for the region's faces only)
  mutable std::size_t work_ = 0;
};

} // namespace spin
