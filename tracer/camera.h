// Pinhole (perspective) and orthographic cameras. Image coordinates are continuous pixels:
// (0, 0) is the top-left corner of the top-left pixel, pixel (i, j) spans [i, i+1) × [j, j+1).
//
// | parameter    | default        | meaning                                        |
// |--------------|----------------|------------------------------------------------|
// | projection   | "perspective"  | or "orthographic"                              |
// | position     | framed on data | eye point                                      |
// | look_at      | data centre    | point at the image centre                      |
// | up           | [0, 0, 1]      | projected to the image's up                    |
// | fov          | 40             | vertical field of view, degrees (perspective)  |
// | view_height  | framed on data | world units spanned vertically (orthographic)  |
#pragma once

#include <optional>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "geometry/ray.h"
#include "scene/scene.h"

namespace gt::tracer {

class Camera {
 public:
  // `settings` must be resolved: position and look_at set (scene::resolveDefaults does that).
  Camera(const scene::CameraSettings& settings, int width, int height);

  geometry::Ray generateRay(const glm::vec2& imagePoint) const;

  // Where a world point lands on the image, or nothing when it is behind the camera.
  std::optional<glm::vec2> project(const glm::vec3& world) const;

  // Distance along the viewing axis: the EXR Z channel.
  float depth(const glm::vec3& world) const;

  const glm::vec3& forward() const { return forward_; }
  const glm::vec3& right() const { return right_; }  // the image's x axis in the world
  const glm::vec3& up() const { return up_; }        // the image's up (its -y) in the world

 private:
  bool orthographic_;
  glm::vec3 eye_;
  glm::vec3 forward_, right_, up_;
  float halfHeight_;  // tan(fov/2) for perspective; half the view height for orthographic
  float aspect_;
  int width_, height_;
};

}  // namespace gt::tracer
