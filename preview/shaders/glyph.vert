// One instance per glyph (preview/glyph_buffer.h, 28 bytes): a billboard that covers the
// glyph's projection exactly: the square around the circle in which the cone of rays from the
// eye tangent to the glyph's bounding ball crosses the plane through its centre (perspective),
// or the square around the ball itself (orthographic). The fragment shader ray-casts the shape.
layout(location = 0) in vec3 aCenter;
layout(location = 1) in uint aDirection;
layout(location = 2) in float aMagnitude;
layout(location = 3) in float aSize;
layout(location = 4) in uint aColor;

uniform mat4 uWorldToClip;
uniform vec3 uEye;
uniform vec3 uForward;
uniform vec3 uUp;
uniform bool uOrthographic;
uniform int uShape;
uniform float uHaloScale;   // the halo shell's scale (1 without halos); see glyph.frag
uniform float uHaloPixels;  // > 0: halo width in pixels at the glyph's distance
uniform float uPixelFootprint;

flat out vec3 vCenter;
flat out vec3 vDirection;
flat out float vMagnitude;
flat out float vSize;
flat out vec4 vColor;
flat out float vHaloScale;
flat out uint vInstance;

// scene::decodeDirection (octahedral, 16 + 16 bits).
vec3 gtDecodeDirection(uint code) {
  if (code == 0xffffffffu) return vec3(0.0);  // scene::kZeroDirection
  const float kScale = 1.0 / 32767.0;
  int qx = int(code & 0xffffu);
  int qy = int(code >> 16);
  if (qx >= 32768) qx -= 65536;
  if (qy >= 32768) qy -= 65536;
  vec2 e = vec2(float(qx), float(qy)) * kScale;
  vec3 v = vec3(e.x, e.y, 1.0 - abs(e.x) - abs(e.y));
  float t = max(-v.z, 0.0);
  v.x += v.x >= 0.0 ? -t : t;
  v.y += v.y >= 0.0 ? -t : t;
  return normalize(v);
}

// scene::unpackColor: sRGB8 + alpha8 to linear RGB + alpha (the exact sRGB curve).
float gtSrgbToLinear(float c) {
  return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}
vec4 gtUnpackColor(uint code) {
  vec4 c = vec4(float(code & 0xffu), float((code >> 8) & 0xffu), float((code >> 16) & 0xffu),
                float(code >> 24)) / 255.0;
  return vec4(gtSrgbToLinear(c.r), gtSrgbToLinear(c.g), gtSrgbToLinear(c.b), c.a);
}

void main() {
  vCenter = aCenter;
  vInstance = uint(gl_InstanceID);
  vDirection = gtDecodeDirection(aDirection);
  vMagnitude = aMagnitude;
  vSize = aSize;
  vColor = gtUnpackColor(aColor);
  float haloScale = uHaloScale;
  if (uHaloPixels > 0.0 && aSize > 0.0) {
    float distance = uOrthographic ? 1.0 : length(aCenter - uEye);
    haloScale = 1.0 + uHaloPixels * uPixelFootprint * distance / aSize;
  }
  vHaloScale = haloScale;
  float radius = gtBoundingRadius(uShape, aSize, aMagnitude) * haloScale;

  vec2 corner = vec2((gl_VertexID & 1) != 0 ? 1.0 : -1.0, (gl_VertexID & 2) != 0 ? 1.0 : -1.0);
  vec3 axis = uOrthographic ? uForward : aCenter - uEye;
  float distance = length(axis);
  if (!uOrthographic && distance <= radius * 1.0001) {
    // The eye is inside the ball: the whole screen, at the near plane.
    gl_Position = vec4(corner, -1.0, 1.0);
    return;
  }
  axis /= distance;
  vec3 side = cross(axis, uUp);
  if (dot(side, side) < 1e-12) side = cross(axis, vec3(1.0, 0.0, 0.0));
  side = normalize(side);
  vec3 up = cross(side, axis);
  float halfSide = uOrthographic ? radius
                             : radius * distance / sqrt(distance * distance - radius * radius);
  vec3 world = aCenter + halfSide * (corner.x * side + corner.y * up);
  gl_Position = uWorldToClip * vec4(world, 1.0);
}
