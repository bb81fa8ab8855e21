#include "spin/render/camera.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace spin::render {

namespace {
// Direction from the target to the eye for Y-up: azimuth about +Y from +Z, elevation above the XZ plane.
glm::vec3 direction(float azimuthDeg, float elevationDeg) {
  const float a = glm::radians(azimuthDeg), e = glm::radians(elevationDeg);
  return {std::cos(e) * std::sin(a), std::sin(e), std::cos(e) * std::cos(a)};
}
} // namespace

glm::vec3 OrbitCamera::eye() const {
  return target + distance * direction(azimuth, elevation);
}

glm::mat4 OrbitCamera::view() const {
  return glm::lookAt(eye(), target, up);
}

float OrbitCamera::viewHeight() const {
  return 2.0f * distance * std::tan(glm::radians(fovY) / 2.0f);
}

glm::mat4 OrbitCamera::projection(float aspect) const {
  const float nearPlane = std::max(distance * 0.01f, 1e-4f), farPlane = distance * 100.0f;
  if (orthographic) {
    const float h = viewHeight() / 2.0f;
    return glm::ortho(-h * aspect, h * aspect, -h, h, -farPlane, farPlane);
  }
  return glm::perspective(glm::radians(fovY), aspect, nearPlane, farPlane);
}

void OrbitCamera::frame(const glm::vec3& center, float radius) {
  target = center;
  radius = std::max(radius, 1e-6f);
  distance = radius / std::sin(glm::radians(fovY) / 2.0f) * 1.05f;
}

void OrbitCamera::orbit(float dAzimuth, float dElevation) {
  azimuth = std::fmod(azimuth + dAzimuth, 360.0f);
  elevation = std::clamp(elevation + dElevation, -89.9f, 89.9f);
}

void OrbitCamera::pan(float dx, float dy) {
  const glm::vec3 forward = glm::normalize(target - eye());
  const glm::vec3 right = glm::normalize(glm::cross(forward, up));
  const glm::vec3 upInView = glm::cross(right, forward);
  const float h = viewHeight();
  target += (-dx * right + -dy * upInView) * h * 0.5f;
}

void OrbitCamera::zoom(float factor) {
  distance = std::clamp(distance * factor, 1e-5f, 1e7f);
}

} // namespace spin::render
