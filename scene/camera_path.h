// Camera paths for movies: [[camera.keyframe]] keys joined by a cubic Hermite curve with
// Catmull-Rom tangents, a [camera.orbit] turntable on top, and [animation]'s map from frame k
// to a camera time and a data time. Pure functions of the settings: the tracer, the preview and
// the tests evaluate the same path.
#pragma once

#include <cstdint>
#include <optional>

#include "scene/scene.h"

namespace gt::scene {

// Whether the camera moves with camera time (keyframes or an enabled orbit).
bool hasCameraPath(const CameraSettings& camera);

// The still camera at camera time `t`: keyframes and orbit evaluated, then cleared, so the
// result renders exactly as a scene file's fixed camera would.
//  - Keyframes: position, look_at and up follow a C1 cubic through every key, with tangents
//    (p[i+1] - p[i-1]) / (t[i+1] - t[i-1]) (one-sided at the ends) so that unevenly spaced keys
//    keep their speed; fov and view_height the same, held within each segment's two keys (a
//    scalar never overshoots past 0). Before the first key and after the last, the end key.
//  - Orbit: position, look_at and up turned by degrees_per_second · t about the axis through
//    center (unset: look_at), right-handed.
// Throws std::logic_error when an orbit needs a position or look_at that is not resolved yet.
CameraSettings cameraAt(const CameraSettings& camera, double t);

// What frame k shows.
struct AnimationTime {
  double camera = 0.0;                   // k / fps
  std::optional<double> data;            // with data_time: t0 + (t1 - t0) · camera / duration
  std::optional<std::int64_t> timestep;  // without: timestep k, as --frames numbers stills
};
AnimationTime animationTime(const AnimationSettings& animation, std::int64_t frame);

// round(duration × fps), at least 1; nullopt without a duration.
std::optional<std::int64_t> animationFrameCount(const AnimationSettings& animation);

}  // namespace gt::scene
