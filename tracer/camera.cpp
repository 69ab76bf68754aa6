#include "tracer/camera.h"

#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace gt::tracer {

Camera::Camera(const scene::CameraSettings& settings, int width, int height)
    : orthographic_(settings.projection == scene::Projection::Orthographic),
      width_(width),
      height_(height) {
  if (!settings.position || !settings.lookAt) {
    throw std::logic_error("Camera needs a resolved position and look_at");
  }
  eye_ = glm::vec3(*settings.position);
  forward_ = glm::normalize(glm::vec3(*settings.lookAt - *settings.position));
  right_ = glm::normalize(glm::cross(forward_, glm::vec3(settings.up)));
  up_ = glm::cross(right_, forward_);
  aspect_ = static_cast<float>(width) / static_cast<float>(height);
  if (orthographic_) {
    halfHeight_ = static_cast<float>(settings.viewHeight.value_or(1.0)) * 0.5f;
  } else {
    halfHeight_ = std::tan(glm::radians(static_cast<float>(settings.fov)) * 0.5f);
  }
}

geometry::Ray Camera::generateRay(const glm::vec2& imagePoint) const {
  // Normalised device coordinates in [−1, 1], y up.
  const float ndcX = 2.0f * imagePoint.x / static_cast<float>(width_) - 1.0f;
  const float ndcY = 1.0f - 2.0f * imagePoint.y / static_cast<float>(height_);
  const glm::vec3 offset = right_ * (ndcX * halfHeight_ * aspect_) + up_ * (ndcY * halfHeight_);
  if (orthographic_) return {eye_ + offset, forward_};
  return {eye_, glm::normalize(forward_ + offset)};
}

std::optional<glm::vec2> Camera::project(const glm::vec3& world) const {
  const glm::vec3 rel = world - eye_;
  const float z = glm::dot(rel, forward_);
  float x = glm::dot(rel, right_);
  float y = glm::dot(rel, up_);
  if (!orthographic_) {
    if (z <= 0.0f) return std::nullopt;
    x /= z;
    y /= z;
  }
  const float ndcX = x / (halfHeight_ * aspect_);
  const float ndcY = y / halfHeight_;
  return glm::vec2((ndcX + 1.0f) * 0.5f * static_cast<float>(width_),
                   (1.0f - ndcY) * 0.5f * static_cast<float>(height_));
}

float Camera::depth(const glm::vec3& world) const {
  return glm::dot(world - eye_, forward_);
}

}  // namespace gt::tracer
