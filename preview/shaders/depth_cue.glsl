// GLSL twin of scene::depthCueFactor (scene/filters.cpp), §3.6's light attenuation: 1 up to
// start, falling linearly to minimum at end, minimum beyond; a step at start where end <= start.
// The glyph and context shaders both take it from here, their uniforms set by
// preview::setDepthCueUniforms; tests/test_preview.cpp compares it with the C++.
uniform bool uAttenuation;
uniform vec3 uAttenuationRange;  // start, end, minimum

float gtDepthCue(float distance) {
  if (!uAttenuation) return 1.0;
  float start = uAttenuationRange.x;
  float end = max(uAttenuationRange.y, start);
  float w = end > start ? clamp((distance - start) / (end - start), 0.0, 1.0)
                        : (distance > start ? 1.0 : 0.0);
  return 1.0 - w * (1.0 - uAttenuationRange.z);
}
