#include "scene/depth_cue.h"

#include <algorithm>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace gt::scene {

void resolveDepthCue(DepthCueSettings& cue, const glm::dvec3& eye, const glm::dvec3& lower,
                     const glm::dvec3& upper) {
  if (!cue.enabled || (cue.start && cue.end)) return;
  const double nearest = glm::length(eye - glm::clamp(eye, lower, upper));
  double farthest = nearest;
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 corner(c & 1 ? upper.x : lower.x, c & 2 ? upper.y : lower.y,
                            c & 4 ? upper.z : lower.z);
    farthest = std::max(farthest, glm::length(eye - corner));
  }
  if (!cue.start) cue.start = cue.end ? std::min(nearest, 0.5 * *cue.end) : nearest;
  if (!cue.end) {
    // A start given beyond the data still needs a falloff of some depth: the data's own.
    const double depth = std::max(farthest - nearest, 1e-9 * std::max(1.0, *cue.start));
    cue.end = farthest > *cue.start ? farthest : *cue.start + depth;
  }
}

float depthCueFactor(const DepthCueSettings& cue, double distance) {
  if (!cue.enabled) return 1.0f;
  const double start = cue.start.value_or(0.0);
  const double end = std::max(cue.end.value_or(start + 1.0), start);
  const double w = end > start ? std::clamp((distance - start) / (end - start), 0.0, 1.0)
                               : (distance > start ? 1.0 : 0.0);
  return static_cast<float>(1.0 - w * (1.0 - cue.minimum));
}

}  // namespace gt::scene
