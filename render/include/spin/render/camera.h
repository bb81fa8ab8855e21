#pragma once
// An orbit camera as users of Blender, MeshLab and research viewers expect: orbit about a target, pan, zoom
// (dolly), frame-all, perspective or orthographic. Pure math (GLM); the app maps mouse and keys onto it.

#include <glm/glm.hpp>

namespace spin::render {

struct OrbitCamera {
  glm::vec3 target{0.0f};
  float distance = 3.0f;   // from the target along the view direction
  float azimuth = 30.0f;   // degrees about +Z (the up axis)... see up below
  float elevation = 20.0f; // degrees above the horizontal plane, clamped to (-89.9, 89.9)
  float fovY = 35.0f;      // degrees (perspective)
  bool orthographic = false;
  glm::vec3 up{0.0f, 1.0f, 0.0f}; // world up: +Y (OBJ convention)

  glm::vec3 eye() const;
  glm::mat4 view() const;
  glm::mat4 projection(float aspect) const;
  /// Centres the target on a bounding sphere and sets the distance so the sphere fills the view.
  void frame(const glm::vec3& center, float radius);
  /// Turntable orbit by degrees.
  void orbit(float dAzimuth, float dElevation);
  /// Moves the target in the view plane by a fraction of the visible height (dx, dy in [-1, 1] units).
  void pan(float dx, float dy);
  /// Multiplies the distance (factor < 1 zooms in).
  void zoom(float factor);
  /// Height of the view at the target, in world units (also the orthographic height).
  float viewHeight() const;
};

} // namespace spin::render
