// Depth cues: the fog of science (§3.5) and light attenuation (§3.6), both a factor of the
// distance from the camera.
#pragma once

#include <glm/vec3.hpp>

#include "scene/scene.h"

namespace gt::scene {

// Depth cues (§3.5 fog, §3.6 light attenuation). resolveDepthCue fills an enabled cue's unset
// start and end with the nearest and farthest point of the box [lower, upper] seen from `eye`
// (resolveDefaults passes the data's bounds, grown by the glyph size). depthCueFactor is 1 up to
// `start`, falls linearly to `minimum` at `end` and stays there; 1 everywhere when disabled.
void resolveDepthCue(DepthCueSettings& cue, const glm::dvec3& eye, const glm::dvec3& lower,
                     const glm::dvec3& upper);
float depthCueFactor(const DepthCueSettings& cue, double distance);

}  // namespace gt::scene
