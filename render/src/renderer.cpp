#include "spin/render/renderer.h"

#include "renderer_internals.h"

#include "spin/io/image.h"

#include "embedded_shaders.h"
#include "spin/base/atomic_write.h"
#include "spin/mesh/geometry.h"

#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/gtc/type_ptr.hpp>
#include <stb_image.h>
#include <stb_image_write.h>

namespace spin::render {

const char* viewName(View v) {
  switch (v) {
  case View::Texture:
    return "texture";
  case View::Checker:
    return "checker";
  case View::Grid:
    return "grid";
  case View::Rho:
    return "rho";
  case View::QuasiConformal:
    return "qc";
  case View::Smooth:
    return "shaded";
  case View::Flat:
    return "flat";
  }
  return "?";
}

bool parseView(const std::string& name, View& out) {
  for (View v : {View::Texture, View::Checker, View::Grid, View::Rho, View::QuasiConformal, View::Smooth, View::Flat})
    if (name == viewName(v)) return out = v, true;
  if (name == "smooth") return out = View::Smooth, true;
  return false;
}

namespace {

GLuint compile(GLenum type, const std::string& source, std::string* error) {
  const GLuint s = glCreateShader(type);
  const char* src = source.c_str();
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    if (error) *error = std::string("shader compilation failed: ") + log;
    glDeleteShader(s);
    return 0;
  }
  return s;
}

GLuint link(const std::string& vert, const std::string& frag, std::string* error) {
  const GLuint v = compile(GL_VERTEX_SHADER, vert, error);
  if (!v) return 0;
  const GLuint f = compile(GL_FRAGMENT_SHADER, frag, error);
  if (!f) return glDeleteShader(v), 0;
  const GLuint p = glCreateProgram();
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    if (error) *error = std::string("shader link failed: ") + log;
    glDeleteProgram(p);
    return 0;
  }
  return p;
}

// Fragment shaders get "#version 330 core" and the colour maps in front of their own text.
std::string fragmentSource(const char* body) {
  return std::string("#version 330 core\n") + shaders::colormap_glsl + "\n" + body;
}

} // namespace

Renderer::Renderer() : d_(std::make_unique<Internals>()) {}

Renderer::~Renderer() {
  glDeleteProgram(d_->meshProgram);
  glDeleteProgram(d_->overlayProgram);
  glDeleteProgram(d_->linesProgram);
  glDeleteVertexArrays(1, &d_->linesVao);
  glDeleteBuffers(1, &d_->linesBuffer);
  d_->full.destroy();
  d_->coarse.destroy();
  glDeleteVertexArrays(1, &d_->overlayVao);
  glDeleteBuffers(1, &d_->overlayBuffer);
  if (d_->texture) glDeleteTextures(1, &d_->texture);
  d_->clearMaterials();
}

std::unique_ptr<Renderer> Renderer::create(std::string* error) {
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  if (major * 10 + minor < 33) {
    if (error)
      *error = "OpenGL 3.3 core is needed, the context has " + std::to_string(major) + "." + std::to_string(minor);
    return nullptr;
  }
  std::unique_ptr<Renderer> r(new Renderer());
  Internals& d = *r->d_;
  d.meshProgram = link(shaders::mesh_vert, fragmentSource(shaders::mesh_frag), error);
  if (!d.meshProgram) return nullptr;
  d.overlayProgram = link(shaders::overlay_vert, fragmentSource(shaders::overlay_frag), error);
  if (!d.overlayProgram) return nullptr;
  d.linesProgram = link(shaders::lines_vert, fragmentSource(shaders::lines_frag), error);
  if (!d.linesProgram) return nullptr;
  d.full.create();
  d.coarse.create();
  glGenVertexArrays(1, &d.overlayVao);
  glGenBuffers(1, &d.overlayBuffer);
  glBindVertexArray(d.overlayVao);
  glBindBuffer(GL_ARRAY_BUFFER, d.overlayBuffer);
  glBufferData(GL_ARRAY_BUFFER, 4 * 3 * sizeof(float), nullptr, GL_DYNAMIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, 3 * sizeof(float), reinterpret_cast<void*>(2 * sizeof(float)));
  // Lines: per corner this end (3), the other end (3), the side (1) and the colour (4).
  glGenVertexArrays(1, &d.linesVao);
  glGenBuffers(1, &d.linesBuffer);
  glBindVertexArray(d.linesVao);
  glBindBuffer(GL_ARRAY_BUFFER, d.linesBuffer);
  const GLsizei stride = 11 * sizeof(float);
  const int sizes[4] = {3, 3, 1, 4}, offsets[4] = {0, 3, 6, 7};
  for (int k = 0; k < 4; ++k) {
    glEnableVertexAttribArray(k);
    glVertexAttribPointer(k, sizes[k], GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<void*>(static_cast<std::uintptr_t>(offsets[k] * sizeof(float))));
  }
  glBindVertexArray(0);
  return r;
}

void Geometry::allocate(const Eigen::MatrixX3i& faces, const Eigen::MatrixXd* cornerUV) {
  F = faces;
  nCorners = 3 * static_cast<int>(F.rows());
  ranges.clear();
  used.clear();
  local.resize(0, 3);
  const size_t n = static_cast<size_t>(nCorners);
  std::vector<float> uv(2 * n, 0.0f);
  if (cornerUV && cornerUV->rows() == F.rows())
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 6; ++k) uv[6 * static_cast<size_t>(f) + k] = static_cast<float>((*cornerUV)(f, k));
  glBindBuffer(GL_ARRAY_BUFFER, uvBuffer);
  glBufferData(GL_ARRAY_BUFFER, uv.size() * sizeof(float), uv.data(), GL_STATIC_DRAW);
  const std::vector<float> zeros(n, 0.0f), ones(n, 1.0f);
  glBindBuffer(GL_ARRAY_BUFFER, rhoBuffer);
  glBufferData(GL_ARRAY_BUFFER, n * sizeof(float), zeros.data(), GL_DYNAMIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, qualityBuffer);
  glBufferData(GL_ARRAY_BUFFER, n * sizeof(float), ones.data(), GL_DYNAMIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, tintBuffer);
  glBufferData(GL_ARRAY_BUFFER, n * sizeof(float), zeros.data(), GL_DYNAMIC_DRAW);
  for (int s = 0; s < 3; ++s) {
    glBindVertexArray(vao[s]);
    glBindBuffer(GL_ARRAY_BUFFER, positionNormal[s]);
    glBufferData(GL_ARRAY_BUFFER, n * 6 * sizeof(float), nullptr, GL_DYNAMIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
    glBindBuffer(GL_ARRAY_BUFFER, uvBuffer);
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
    glBindBuffer(GL_ARRAY_BUFFER, rhoBuffer);
    glEnableVertexAttribArray(3);
    glVertexAttribPointer(3, 1, GL_FLOAT, GL_FALSE, 0, nullptr);
    glBindBuffer(GL_ARRAY_BUFFER, qualityBuffer);
    glEnableVertexAttribArray(4);
    glVertexAttribPointer(4, 1, GL_FLOAT, GL_FALSE, 0, nullptr);
    // The original position under every corner (circles on the surface are measured on the original surface).
    glBindBuffer(GL_ARRAY_BUFFER, positionNormal[0]);
    glEnableVertexAttribArray(5);
    glVertexAttribPointer(5, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glBindBuffer(GL_ARRAY_BUFFER, tintBuffer);
    glEnableVertexAttribArray(6);
    glVertexAttribPointer(6, 1, GL_FLOAT, GL_FALSE, 0, nullptr);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, indexBuffer);
    glBindVertexArray(0);
  }
}

void Renderer::setMesh(const TriMesh& mesh) {
  Internals& d = *d_;
  d.standIn.reset();
  d.coarse.allocate(Eigen::MatrixX3i(), nullptr);
  d.full.allocate(mesh.F, mesh.hasUV ? &mesh.cornerUV : nullptr);
  d.rho.resize(0), d.quality.resize(0), d.tint.resize(0);
  d.staleRho = d.staleQuality = d.staleTint = false;
  d.hasTint = false;
  d.hasTarget = false;
  for (int s = 0; s < 3; ++s) d.uploadPositions(s, mesh.V);
  d.rhoMaxAbs = 0;
  clearTexture();
}

void Renderer::setStandIn(std::shared_ptr<const StandIn> standIn) {
  Internals& d = *d_;
  if (standIn) {
    const StandIn& s = *standIn;
    const size_t nC = static_cast<size_t>(s.nFaces());
    const int nF = static_cast<int>(d.full.F.rows());
    const auto within = [](const std::vector<int>& v, int lo, int hi) {
      return std::all_of(v.begin(), v.end(), [&](int x) { return x >= lo && x < hi; });
    };
    const bool fits = nC > 0 && s.F.minCoeff() >= 0 && s.F.maxCoeff() < d.positions[0].rows() &&
                      s.transfer.target.size() == static_cast<size_t>(nF) && s.transfer.fineArea.size() == nF &&
                      s.fineFace.size() == nC && static_cast<size_t>(s.transfer.mappedArea.size()) == nC &&
                      s.transfer.fallback.size() == nC && within(s.transfer.target, 0, static_cast<int>(nC)) &&
                      within(s.transfer.fallback, -1, nF) && within(s.fineFace, -1, nF);
    if (!fits) standIn.reset(); // not of this mesh
  }
  d.flushFull(); // the mesh takes what it was waiting for: from now on it waits again only with a stand-in
  d.standIn = std::move(standIn);
  if (!d.standIn) {
    d.coarse.allocate(Eigen::MatrixX3i(), nullptr);
    return;
  }
  const StandIn& s = *d.standIn;
  d.coarse.allocate(s.F, s.cornerUV.rows() == s.F.rows() ? &s.cornerUV : nullptr);
  // The vertices the stand-in uses, renumbered in order.
  std::vector<int> number(static_cast<size_t>(d.positions[0].rows()), -1);
  d.coarse.local.resize(s.F.rows(), 3);
  for (Eigen::Index t = 0; t < s.F.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      int& n = number[s.F(t, k)];
      if (n < 0) n = static_cast<int>(d.coarse.used.size()), d.coarse.used.push_back(s.F(t, k));
      d.coarse.local(t, k) = n;
    }
  for (int k = 0; k < 3; ++k) d.coarse.uploadPositions(k, d.positions[k]);
  if (d.rho.size()) d.coarse.uploadFaceScalar(d.coarse.rhoBuffer, s.transfer.apply(d.rho));
  if (d.quality.size()) d.coarse.uploadFaceScalar(d.coarse.qualityBuffer, s.transfer.apply(d.quality));
  if (d.tint.size()) d.coarse.uploadFaceScalar(d.coarse.tintBuffer, s.transfer.apply(d.tint));
  d.standInRanges();
}

void Renderer::catchUp() {
  d_->flushFull();
}

void Renderer::finish() {
  glFinish();
}

int Renderer::lastDrawnFaces() const {
  return d_->lastDrawn;
}

bool Renderer::hasStandIn() const {
  return d_->standIn != nullptr;
}

int Renderer::drawnFaces(bool standIn) const {
  return static_cast<int>((standIn && d_->standIn ? d_->coarse : d_->full).F.rows());
}

void Renderer::updatePositions(Surface surface, const Eigen::MatrixX3d& positions) {
  SPIN_ASSERT(positions.rows() * 3 <= d_->full.nCorners || d_->full.F.rows() == 0, "positions do not match the mesh");
  d_->uploadPositions(static_cast<int>(surface), positions);
  if (surface == Surface::Target) d_->hasTarget = true;
}

void Renderer::setRho(const Eigen::VectorXd& rho) {
  d_->setFaceScalar(d_->rho, d_->staleRho, &Geometry::rhoBuffer, rho);
  d_->rhoMaxAbs = rho.size() ? static_cast<float>(rho.cwiseAbs().maxCoeff()) : 0.0f;
}

void Renderer::setFaceTint(const Eigen::VectorXd& weight) {
  d_->setFaceScalar(d_->tint, d_->staleTint, &Geometry::tintBuffer, weight); // zeros where it has no entry
  d_->hasTint = weight.size() > 0;
}

void Renderer::setQuality(const Eigen::VectorXd& q, double, double) {
  d_->setFaceScalar(d_->quality, d_->staleQuality, &Geometry::qualityBuffer, q);
}

void Renderer::bounds(Surface surface, float center[3], float* radius) const {
  const int s = static_cast<int>(surface);
  d_->updateBounds(s);
  for (int k = 0; k < 3; ++k) center[k] = d_->center[s][k];
  *radius = d_->radius[s];
}

void Renderer::draw(const OrbitCamera& camera, const DrawOptions& o, const Viewport& vp) {
  Internals& d = *d_;
  glViewport(vp.x, vp.y, vp.width, vp.height);
  glEnable(GL_SCISSOR_TEST);
  glScissor(vp.x, vp.y, vp.width, vp.height);
  glClearColor(o.background[0], o.background[1], o.background[2], o.transparentBackground ? 0.0f : 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  if (d.full.nCorners == 0 || vp.width <= 0 || vp.height <= 0) return;
  const bool coarse = o.standIn && d.standIn;
  if (!coarse) d.flushFull();
  Geometry& g = coarse ? d.coarse : d.full;
  d.lastDrawn = static_cast<int>(g.F.rows());

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glUseProgram(d.meshProgram);
  const float aspect = static_cast<float>(vp.width) / static_cast<float>(vp.height);
  glUniformMatrix4fv(glGetUniformLocation(d.meshProgram, "uView"), 1, GL_FALSE, glm::value_ptr(camera.view()));
  glUniformMatrix4fv(glGetUniformLocation(d.meshProgram, "uProjection"), 1, GL_FALSE,
                     glm::value_ptr(camera.projection(aspect)));
  glUniform1i(glGetUniformLocation(d.meshProgram, "uMode"), static_cast<int>(o.view));
  glUniform1i(glGetUniformLocation(d.meshProgram, "uHasTexture"), d.hasTexture ? 1 : 0);
  glUniform1f(glGetUniformLocation(d.meshProgram, "uUVScale"), o.uvScale);
  const float range = o.rhoRange > 0 ? o.rhoRange : d.rhoMaxAbs;
  glUniform1f(glGetUniformLocation(d.meshProgram, "uRhoRange"), range);
  glUniform1i(glGetUniformLocation(d.meshProgram, "uWireframe"), o.wireframe && !coarse ? 1 : 0);
  d.setCircles(o.circles);
  glUniform1f(glGetUniformLocation(d.meshProgram, "uFaceTintStrength"), d.hasTint ? o.faceTint.strength : 0.0f);
  glUniform3fv(glGetUniformLocation(d.meshProgram, "uFaceTintColor"), 1, o.faceTint.color);
  glUniform1f(glGetUniformLocation(d.meshProgram, "uAlpha"), 1.0f);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, d.texture);
  if (d.texture) {
    const GLint wrap = o.textureRepeat ? GL_REPEAT : GL_CLAMP_TO_EDGE;
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap);
  }
  glUniform1i(glGetUniformLocation(d.meshProgram, "uTexture"), 0);
  glUniform1i(glGetUniformLocation(d.meshProgram, "uHasColor"), 0);
  glBindVertexArray(g.vao[static_cast<int>(o.surface)]);
  if (o.view == View::Texture && !g.ranges.empty()) {
    for (const Geometry::Range& r : g.ranges) { // each material its own texture or colour
      glUniform1i(glGetUniformLocation(d.meshProgram, "uHasTexture"), r.texture ? 1 : 0);
      glUniform1i(glGetUniformLocation(d.meshProgram, "uHasColor"), r.hasColor ? 1 : 0);
      glUniform3fv(glGetUniformLocation(d.meshProgram, "uColor"), 1, r.color);
      glBindTexture(GL_TEXTURE_2D, r.texture);
      if (r.texture) {
        const GLint wrap = o.textureRepeat ? GL_REPEAT : GL_CLAMP_TO_EDGE;
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap);
      }
      glDrawElements(GL_TRIANGLES, r.count, GL_UNSIGNED_INT,
                     reinterpret_cast<void*>(static_cast<std::uintptr_t>(r.first) * sizeof(GLuint)));
    }
    glUniform1i(glGetUniformLocation(d.meshProgram, "uHasColor"), 0);
  } else {
    glDrawArrays(GL_TRIANGLES, 0, g.nCorners);
  }
  glBindVertexArray(0);
  for (const TranslucentSurface& t : o.translucent) {
    if (t.surface == o.surface || (t.surface == Surface::Target && !d.hasTarget)) continue;
    // Another surface over this one, translucent and flat-coloured: depth-tested, not written, blended.
    glUniform1i(glGetUniformLocation(d.meshProgram, "uMode"), static_cast<int>(View::Smooth));
    glUniform1i(glGetUniformLocation(d.meshProgram, "uWireframe"), 0);
    d.setCircles({});
    glUniform1f(glGetUniformLocation(d.meshProgram, "uFaceTintStrength"), 0.0f);
    glUniform1f(glGetUniformLocation(d.meshProgram, "uAlpha"), t.alpha);
    glUniform3fv(glGetUniformLocation(d.meshProgram, "uTint"), 1, t.color);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    glBindVertexArray(g.vao[static_cast<int>(t.surface)]);
    glDrawArrays(GL_TRIANGLES, 0, g.nCorners);
    glBindVertexArray(0);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    glUniform1f(glGetUniformLocation(d.meshProgram, "uAlpha"), 1.0f);
  }

  if (o.lines && o.lines->size() > 0) d.drawLines(camera, *o.lines, o.lines, vp);

  if (o.colorBar && (o.view == View::Rho || o.view == View::QuasiConformal)) {
    // A vertical bar at the right edge: bottom = -range (rho) or Q = 1, top = +range or Q = 1.5.
    const float x0 = 1.0f - 60.0f / vp.width, x1 = 1.0f - 36.0f / vp.width, y0 = -0.7f, y1 = 0.7f;
    const float t0 = o.view == View::Rho ? -1.0f : 0.0f;
    const float quad[12] = {x0, y0, t0, x1, y0, t0, x0, y1, 1.0f, x1, y1, 1.0f};
    glDisable(GL_DEPTH_TEST);
    glUseProgram(d.overlayProgram);
    glUniform1i(glGetUniformLocation(d.overlayProgram, "uMode"), static_cast<int>(o.view));
    glBindVertexArray(d.overlayVao);
    glBindBuffer(GL_ARRAY_BUFFER, d.overlayBuffer);
    glBufferSubData(GL_ARRAY_BUFFER, 0, sizeof quad, quad);
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    glBindVertexArray(0);
    glEnable(GL_DEPTH_TEST);
  }
  glUseProgram(0);
}

std::vector<std::uint8_t> Renderer::readPixels(const Viewport& vp) {
  std::vector<std::uint8_t> bottomUp(static_cast<size_t>(vp.width) * vp.height * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(vp.x, vp.y, vp.width, vp.height, GL_RGBA, GL_UNSIGNED_BYTE, bottomUp.data());
  std::vector<std::uint8_t> topDown(bottomUp.size());
  const size_t row = static_cast<size_t>(vp.width) * 4;
  for (int y = 0; y < vp.height; ++y)
    std::copy_n(&bottomUp[static_cast<size_t>(vp.height - 1 - y) * row], row, &topDown[static_cast<size_t>(y) * row]);
  return topDown;
}

float Renderer::readDepth(int x, int y) {
  float depth = 1.0f;
  glReadPixels(x, y, 1, 1, GL_DEPTH_COMPONENT, GL_FLOAT, &depth);
  return depth;
}

Status Renderer::renderOffscreen(int w, int h, const std::function<void(const Viewport&)>& draw,
                                 std::vector<std::uint8_t>& rgba) {
  if (w <= 0 || h <= 0 || w > 16384 || h > 16384)
    return Status::invalid("the offscreen size " + std::to_string(w) + " x " + std::to_string(h) + " is not usable");
  GLint previousFramebuffer = 0;
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &previousFramebuffer);
  GLuint fbo = 0, color = 0, depth = 0;
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glGenRenderbuffers(1, &color);
  glBindRenderbuffer(GL_RENDERBUFFER, color);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
  glGenRenderbuffers(1, &depth);
  glBindRenderbuffer(GL_RENDERBUFFER, depth);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
  glBindRenderbuffer(GL_RENDERBUFFER, 0);
  Status s;
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    s = Status::fail(StatusCode::InternalError,
                     "cannot make an offscreen framebuffer of " + std::to_string(w) + " x " + std::to_string(h));
  } else {
    draw(Viewport{0, 0, w, h});
    glFinish();
    rgba = readPixels({0, 0, w, h});
    if (glGetError() != GL_NO_ERROR) s = Status::fail(StatusCode::InternalError, "OpenGL reported an error");
  }
  glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(previousFramebuffer));
  glDeleteRenderbuffers(1, &color);
  glDeleteRenderbuffers(1, &depth);
  glDeleteFramebuffers(1, &fbo);
  return s;
}

Status writePng(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgba) {
  if (width <= 0 || height <= 0 || rgba.size() != static_cast<size_t>(width) * height * 4)
    return Status::invalid(path + ": no pixels to write");
  return writePngPixels(path, width, height, 4, rgba.data());
}

} // namespace spin::render
