#pragma once
// Renderer's insides, shared by renderer.cpp (set-up, uploads, drawing, pixels) and renderer_materials.cpp
// (materials and textures). Not a public header.

#include "spin/render/renderer.h"

#include "spin/mesh/geometry.h"
#include "spin/mesh/stand_in.h"

#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <glm/gtc/type_ptr.hpp>
#include <string>
#include <vector>

namespace spin::render {

// One level of the drawn mesh (the mesh itself, or its stand-in): one vertex per face corner, per surface the
// positions and normals, and the corners' UVs and per-face scalars shared by the three surfaces.
struct Geometry {
  GLuint vao[3] = {0, 0, 0};            // per surface: original, deformed, target
  GLuint positionNormal[3] = {0, 0, 0}; // per surface: 6 floats per corner
  GLuint uvBuffer = 0, rhoBuffer = 0, qualityBuffer = 0, tintBuffer = 0;
  GLuint indexBuffer = 0; // the corners grouped by material (ranges)
  // Materials (setMaterials): one range of the index buffer per material.
  struct Range {
    int first = 0, count = 0; // in corners of the index buffer
    GLuint texture = 0;       // 0: none
    bool hasColor = false;
    float color[3] = {1, 1, 1};
  };
  std::vector<Range> ranges;
  Eigen::MatrixX3i F; // in the mesh's vertex numbers (a stand-in's too)
  int nCorners = 0;
  // A stand-in uses few of the mesh's vertices: those (used) and F in their numbers (local), so its normals
  // cost its own size. Empty for the mesh itself.
  std::vector<int> used;
  Eigen::MatrixX3i local;

  void create() {
    glGenVertexArrays(3, vao);
    glGenBuffers(3, positionNormal);
    glGenBuffers(1, &uvBuffer);
    glGenBuffers(1, &rhoBuffer);
    glGenBuffers(1, &qualityBuffer);
    glGenBuffers(1, &tintBuffer);
    glGenBuffers(1, &indexBuffer);
  }
  void destroy() {
    glDeleteVertexArrays(3, vao);
    glDeleteBuffers(3, positionNormal);
    glDeleteBuffers(1, &uvBuffer);
    glDeleteBuffers(1, &rhoBuffer);
    glDeleteBuffers(1, &qualityBuffer);
    glDeleteBuffers(1, &tintBuffer);
    glDeleteBuffers(1, &indexBuffer);
  }
  /// Sizes the buffers for triangles F (cornerUV: #F x 6, or null for zeros), binds the attributes, clears
  /// rho, quality and tint; positions are left for uploadPositions.
  void allocate(const Eigen::MatrixX3i& faces, const Eigen::MatrixXd* cornerUV);
  void uploadPositions(int s, const Eigen::MatrixX3d& positions) {
    const bool compact = !used.empty();
    Eigen::MatrixX3d P;
    if (compact) {
      P.resize(static_cast<Eigen::Index>(used.size()), 3);
      for (size_t i = 0; i < used.size(); ++i) P.row(static_cast<Eigen::Index>(i)) = positions.row(used[i]);
    }
    const Eigen::MatrixX3d& X = compact ? P : positions;
    const Eigen::MatrixX3i& T = compact ? local : F;
    const Eigen::MatrixX3d N = vertexNormals(X, T);
    std::vector<float> data(static_cast<size_t>(nCorners) * 6);
    for (int f = 0; f < T.rows(); ++f)
      for (int c = 0; c < 3; ++c) {
        float* out = &data[(static_cast<size_t>(f) * 3 + c) * 6];
        const int v = T(f, c);
        for (int k = 0; k < 3; ++k) out[k] = static_cast<float>(X(v, k)), out[3 + k] = static_cast<float>(N(v, k));
      }
    glBindBuffer(GL_ARRAY_BUFFER, positionNormal[s]);
    glBufferSubData(GL_ARRAY_BUFFER, 0, data.size() * sizeof(float), data.data());
  }
  void uploadFaceScalar(GLuint buffer, const Eigen::VectorXd& perFace) {
    std::vector<float> data(nCorners, 0.0f);
    for (int f = 0; f < F.rows() && f < perFace.size(); ++f)
      data[3 * f] = data[3 * f + 1] = data[3 * f + 2] = static_cast<float>(perFace[f]);
    glBindBuffer(GL_ARRAY_BUFFER, buffer);
    glBufferSubData(GL_ARRAY_BUFFER, 0, data.size() * sizeof(float), data.data());
  }
  /// Groups the corners by material: slot[f] in [0, templates.size()) is face f's range (0: no material);
  /// each range takes its texture and colour from its template.
  void setRanges(const std::vector<int>& slot, const std::vector<Range>& templates);
};

struct Renderer::Internals {
  GLuint meshProgram = 0, overlayProgram = 0;
  Geometry full;   // the mesh
  Geometry coarse; // its stand-in (setStandIn), when it has one
  std::shared_ptr<const StandIn> standIn;
  // What the surfaces, rho, quality and tint are now, as last given (the stand-in takes them when it comes),
  // and which of them the full mesh's buffers have not taken yet: with a stand-in, the mesh's uploads wait
  // for a draw of the mesh itself, so a frame of the stand-in never pays for them.
  Eigen::MatrixX3d positions[3];
  Eigen::VectorXd rho, quality, tint;
  bool stalePositions[3] = {false, false, false};
  bool staleRho = false, staleQuality = false, staleTint = false;
  std::vector<int> faceSlot;                  // per face of the mesh: its material range (setMaterials)
  std::vector<Geometry::Range> slotTemplates; // per slot: its texture and colour
  bool hasTint = false;
  GLuint overlayVao = 0, overlayBuffer = 0;
  GLuint linesProgram = 0, linesVao = 0, linesBuffer = 0;
  const LineSet* uploadedLines = nullptr; // the set linesBuffer holds
  std::weak_ptr<const LineSet> uploadedLinesOwner;
  int nLineCorners = 0;
  GLuint texture = 0;
  std::vector<GLuint> materialTextures;
  void clearMaterials() {
    if (!materialTextures.empty())
      glDeleteTextures(static_cast<GLsizei>(materialTextures.size()), materialTextures.data());
    materialTextures.clear();
    full.ranges.clear();
    coarse.ranges.clear();
    faceSlot.clear();
    slotTemplates.clear();
  }
  float rhoMaxAbs = 0;
  bool hasTexture = false;
  float center[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  float radius[3] = {1, 1, 1};
  bool boundsStale[3] = {false, false, false}; // computed when asked for (Renderer::bounds)
  bool hasTarget = false;
  int lastDrawn = 0; // faces of the last draw

  void uploadPositions(int s, const Eigen::MatrixX3d& p) {
    positions[s] = p;
    if (standIn) {
      coarse.uploadPositions(s, p);
      stalePositions[s] = true;
    } else {
      full.uploadPositions(s, p);
      stalePositions[s] = false;
    }
    boundsStale[s] = true;
  }
  /// Bounding sphere of a surface: box centre and the largest distance from it.
  void updateBounds(int s) {
    if (!boundsStale[s]) return;
    boundsStale[s] = false;
    const Eigen::MatrixX3d& p = positions[s];
    if (p.rows() == 0) return;
    const Eigen::RowVector3d lo = p.colwise().minCoeff(), hi = p.colwise().maxCoeff();
    const Eigen::RowVector3d mid = 0.5 * (lo + hi);
    for (int k = 0; k < 3; ++k) center[s][k] = static_cast<float>(mid[k]);
    radius[s] = static_cast<float>((p.rowwise() - mid).rowwise().norm().maxCoeff());
  }
  /// A per-face scalar of the mesh: kept, given to the stand-in at once and to the mesh now or at its next draw.
  void setFaceScalar(Eigen::VectorXd& kept, bool& stale, GLuint Geometry::*buffer, const Eigen::VectorXd& perFace) {
    kept = perFace;
    if (standIn) {
      coarse.uploadFaceScalar(coarse.*buffer, perFace.size() ? standIn->transfer.apply(perFace) : perFace);
      stale = true;
    } else {
      full.uploadFaceScalar(full.*buffer, perFace);
      stale = false;
    }
  }
  /// The stand-in's material ranges: each coarse face in the range of the fine face under it.
  void standInRanges() {
    if (!standIn || faceSlot.empty()) return;
    std::vector<int> slot(standIn->nFaces(), 0);
    for (int t = 0; t < standIn->nFaces(); ++t) {
      const int f = standIn->fineFace[t];
      if (f >= 0 && f < static_cast<int>(faceSlot.size())) slot[t] = faceSlot[f];
    }
    coarse.setRanges(slot, slotTemplates);
  }
  /// The mesh program's circles on the surface (DrawOptions::circles; the first kMaxSurfaceCircles).
  void setCircles(const std::vector<SurfaceCircle>& circles) {
    const int n = static_cast<int>(std::min<std::size_t>(circles.size(), kMaxSurfaceCircles));
    glUniform1i(glGetUniformLocation(meshProgram, "uCircleCount"), n);
    for (int i = 0; i < n; ++i) {
      const SurfaceCircle& c = circles[static_cast<std::size_t>(i)];
      const std::string at = "[" + std::to_string(i) + "]";
      glUniform3fv(glGetUniformLocation(meshProgram, ("uCircleCenter" + at).c_str()), 1, c.center);
      glUniform1f(glGetUniformLocation(meshProgram, ("uCircleRadius" + at).c_str()), c.radius);
      glUniform3fv(glGetUniformLocation(meshProgram, ("uCircleColor" + at).c_str()), 1, c.color);
      glUniform1f(glGetUniformLocation(meshProgram, ("uCircleFill" + at).c_str()), c.fill);
    }
  }
  /// Before a draw of the mesh itself: what it has not taken yet.
  void flushFull() {
    for (int s = 0; s < 3; ++s)
      if (stalePositions[s]) full.uploadPositions(s, positions[s]), stalePositions[s] = false;
    if (staleRho) full.uploadFaceScalar(full.rhoBuffer, rho), staleRho = false;
    if (staleQuality) full.uploadFaceScalar(full.qualityBuffer, quality), staleQuality = false;
    if (staleTint) full.uploadFaceScalar(full.tintBuffer, tint), staleTint = false;
  }

  void drawLines(const OrbitCamera& camera, const LineSet& lines, const std::shared_ptr<const LineSet>& owner,
                 const Viewport& vp) {
    if (uploadedLines != &lines || uploadedLinesOwner.lock() != owner) {
      // Two triangles per segment: corners (a, -1) (a, +1) (b, -1) and (b, -1) (a, +1) (b, +1), b's side flipped
      // (its "other" end is a, so its normal points the other way).
      const std::size_t n = std::min(lines.size(), lines.points.size() / 6);
      std::vector<float> data;
      data.reserve(n * 6 * 11);
      for (std::size_t i = 0; i < n; ++i) {
        const float* a = &lines.points[6 * i];
        const float* b = a + 3;
        const float* c = &lines.colors[4 * i];
        const auto corner = [&](const float* self, const float* other, float side) {
          data.insert(data.end(), self, self + 3);
          data.insert(data.end(), other, other + 3);
          data.push_back(side);
          data.insert(data.end(), c, c + 4);
        };
        corner(a, b, -1), corner(a, b, 1), corner(b, a, 1);
        corner(b, a, 1), corner(a, b, 1), corner(b, a, -1);
      }
      glBindBuffer(GL_ARRAY_BUFFER, linesBuffer);
      glBufferData(GL_ARRAY_BUFFER, data.size() * sizeof(float), data.data(), GL_DYNAMIC_DRAW);
      nLineCorners = static_cast<int>(n * 6);
      uploadedLines = &lines;
      uploadedLinesOwner = owner;
    }
    const float aspect = static_cast<float>(vp.width) / static_cast<float>(vp.height);
    glUseProgram(linesProgram);
    glUniformMatrix4fv(glGetUniformLocation(linesProgram, "uView"), 1, GL_FALSE, glm::value_ptr(camera.view()));
    glUniformMatrix4fv(glGetUniformLocation(linesProgram, "uProjection"), 1, GL_FALSE,
                       glm::value_ptr(camera.projection(aspect)));
    glUniform2f(glGetUniformLocation(linesProgram, "uViewportSize"), static_cast<float>(vp.width),
                static_cast<float>(vp.height));
    glUniform1f(glGetUniformLocation(linesProgram, "uWidth"), lines.width);
    glUniform1f(glGetUniformLocation(linesProgram, "uDepthBias"), 2e-4f);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    glBindVertexArray(linesVao);
    if (lines.hiddenAlpha > 0) { // behind the surface: faint
      glDepthFunc(GL_GREATER);
      glUniform1f(glGetUniformLocation(linesProgram, "uAlphaScale"), lines.hiddenAlpha);
      glDrawArrays(GL_TRIANGLES, 0, nLineCorners);
    }
    glDepthFunc(GL_LEQUAL);
    glUniform1f(glGetUniformLocation(linesProgram, "uAlphaScale"), 1.0f);
    glDrawArrays(GL_TRIANGLES, 0, nLineCorners);
    glBindVertexArray(0);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }
};

} // namespace spin::render
