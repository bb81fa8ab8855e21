#version 330 core
// Wide lines as screen-aligned quads (core profile lines are one pixel wide): each corner of a segment's quad
// gets both ends and a side; the quad is offset from the segment by half the width in pixels.
layout(location = 0) in vec3 aThis;  // the end this corner sits at
layout(location = 1) in vec3 aOther; // the segment's other end
layout(location = 2) in float aSide; // -1 or +1: which side of the segment
layout(location = 3) in vec4 aColor;

uniform mat4 uView;
uniform mat4 uProjection;
uniform vec2 uViewportSize; // pixels
uniform float uWidth;       // pixels
uniform float uDepthBias;   // in normalised device depth, towards the camera

out vec4 vColor;

void main() {
  vec4 a = uProjection * uView * vec4(aThis, 1.0);
  vec4 b = uProjection * uView * vec4(aOther, 1.0);
  vColor = aColor;
  if (a.w <= 1e-6 || b.w <= 1e-6) { // an end behind the camera: drop the segment
    gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
    return;
  }
  vec2 pa = a.xy / a.w * 0.5 * uViewportSize, pb = b.xy / b.w * 0.5 * uViewportSize;
  vec2 d = pb - pa;
  vec2 n = length(d) > 1e-6 ? normalize(vec2(-d.y, d.x)) : vec2(0.0, 1.0);
  vec2 offset = n * aSide * 0.5 * uWidth / (0.5 * uViewportSize);
  gl_Position = vec4(a.xy + offset * a.w, a.z - uDepthBias * a.w, a.w);
}
