// Context geometry (preview/context_renderer.h): world-space triangles through the tracer's
// camera (uWorldToClip, the same matrix the glyph billboards use).
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec3 aColor;
layout(location = 3) in vec2 aSt;

uniform mat4 uWorldToClip;

out vec3 vPosition;
out vec3 vNormal;
out vec3 vColor;
out vec2 vSt;

void main() {
  vPosition = aPosition;
  vNormal = aNormal;
  vColor = aColor;
  vSt = aSt;
  gl_Position = uWorldToClip * vec4(aPosition, 1.0);
}
