// GLSL twin of geometry::frameAround (geometry/frame.h): Duff et al.'s orthonormal basis
// (JCGT 2017), with −0 taken as +0 for the reason given there. The preview prepends this file
// to every shader that needs a frame: the shapes (triglyph orientation, a square's fallback
// axes), the cross texture's arms and the hemisphere SSAO's sample directions.
void gtFrameAround(vec3 axis, out vec3 tangent, out vec3 bitangent) {
  float sign = axis.z >= 0.0 ? 1.0 : -1.0;
  float a = -1.0 / (sign + axis.z);
  float b = axis.x * axis.y * a;
  tangent = vec3(1.0 + sign * axis.x * axis.x * a, sign * b, -sign * axis.x);
  bitangent = vec3(b, sign + axis.y * axis.y * a, -axis.y);
}
