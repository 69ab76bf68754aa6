#include "scene/camera_path.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace gt::scene {
namespace {

// Hermite basis on s in [0, 1]: value h00 p0 + h10 m0 + h01 p1 + h11 m1 (tangents times h).
template <class T>
T hermite(const T& p0, const T& m0, const T& p1, const T& m1, double s) {
  const double s2 = s * s;
  const double s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 +
         (s3 - s2) * m1;
}

// The Catmull-Rom tangent (per second) of `value` at key i.
template <class T, class Get>
T tangent(const std::vector<CameraKeyframe>& keys, std::size_t i, Get value) {
  const std::size_t lo = i == 0 ? 0 : i - 1;
  const std::size_t hi = std::min(i + 1, keys.size() - 1);
  return (value(keys[hi]) - value(keys[lo])) / (keys[hi].time - keys[lo].time);
}

// `value` along the path at time t inside segment [i, i + 1].
template <class T, class Get>
T along(const std::vector<CameraKeyframe>& keys, std::size_t i, double t, Get value) {
  const double h = keys[i + 1].time - keys[i].time;
  const double s = (t - keys[i].time) / h;
  return hermite<T>(value(keys[i]), h * tangent<T>(keys, i, value), value(keys[i + 1]),
                    h * tangent<T>(keys, i + 1, value), s);
}

// Rodrigues' rotation of v about the unit axis k by `angle` radians.
glm::dvec3 rotate(const glm::dvec3& v, const glm::dvec3& k, double angle) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  return v * c + glm::cross(k, v) * s + k * glm::dot(k, v) * (1.0 - c);
}

}  // namespace

bool hasCameraPath(const CameraSettings& camera) {
  return !camera.keyframes.empty() || camera.orbit.enabled;
}

CameraSettings cameraAt(const CameraSettings& camera, double t) {
  CameraSettings out = camera;
  out.keyframes.clear();
  out.orbit = CameraOrbit{};
  const std::vector<CameraKeyframe>& keys = camera.keyframes;
  if (!keys.empty()) {
    const auto fovOf = [&](const CameraKeyframe& k) { return k.fov.value_or(camera.fov); };
    const auto heightOf = [&](const CameraKeyframe& k) {
      return k.viewHeight ? std::optional<double>(*k.viewHeight) : camera.viewHeight;
    };
    const auto set = [&](const CameraKeyframe& k) {
      out.position = k.position;
      out.lookAt = k.lookAt;
      out.up = k.up;
      out.fov = fovOf(k);
      out.viewHeight = heightOf(k);
    };
    if (keys.size() == 1 || t <= keys.front().time) {
      set(keys.front());
    } else if (t >= keys.back().time) {
      set(keys.back());
    } else {
      // The segment holding t: the last key at or before it.
      const auto next =
          std::upper_bound(keys.begin(), keys.end(), t,
                           [](double v, const CameraKeyframe& k) { return v < k.time; });
      const auto i = static_cast<std::size_t>(next - keys.begin()) - 1;
      out.position =
          along<glm::dvec3>(keys, i, t, [](const CameraKeyframe& k) { return k.position; });
      out.lookAt = along<glm::dvec3>(keys, i, t, [](const CameraKeyframe& k) { return k.lookAt; });
      out.up = along<glm::dvec3>(keys, i, t, [](const CameraKeyframe& k) { return k.up; });
      const auto held = [&](double v, double a, double b) {
        return std::clamp(v, std::min(a, b), std::max(a, b));
      };
      out.fov = held(along<double>(keys, i, t, fovOf), fovOf(keys[i]), fovOf(keys[i + 1]));
      if (heightOf(keys[i]) && heightOf(keys[i + 1])) {
        const auto h = [&](const CameraKeyframe& k) { return heightOf(k).value_or(1.0); };
        out.viewHeight = held(along<double>(keys, i, t, h), h(keys[i]), h(keys[i + 1]));
      }
    }
  }
  if (camera.orbit.enabled) {
    if (!out.position || !out.lookAt)
      throw std::logic_error("cameraAt: an orbit needs a resolved position and look_at");
    const glm::dvec3 axis = glm::normalize(camera.orbit.axis);
    const glm::dvec3 center = camera.orbit.center.value_or(*out.lookAt);
    const double angle = glm::radians(camera.orbit.degreesPerSecond * t);
    out.position = center + rotate(*out.position - center, axis, angle);
    out.lookAt = center + rotate(*out.lookAt - center, axis, angle);
    out.up = rotate(out.up, axis, angle);
  }
  return out;
}

AnimationTime animationTime(const AnimationSettings& animation, std::int64_t frame) {
  AnimationTime at;
  at.camera = static_cast<double>(frame) / animation.fps;
  if (animation.dataTime && animation.duration) {
    const glm::dvec2 span = *animation.dataTime;
    at.data = span.x + (span.y - span.x) * at.camera / *animation.duration;
  } else {
    at.timestep = frame;
  }
  return at;
}

std::optional<std::int64_t> animationFrameCount(const AnimationSettings& animation) {
  if (!animation.duration) return std::nullopt;
  return std::max<std::int64_t>(1, std::llround(*animation.duration * animation.fps));
}

}  // namespace gt::scene
