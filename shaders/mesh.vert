#version 330 core
// One vertex per face corner: per-face values arrive identical at the three corners.
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUV;
layout(location = 3) in float aRho;
layout(location = 4) in float aQuality;
layout(location = 5) in vec3 aReference; // the original position (circles on the surface are measured there)
layout(location = 6) in float aFaceTint; // the face's tint weight, in [0, 1]

uniform mat4 uView;
uniform mat4 uProjection;

out vec3 vPositionView;
out vec3 vNormalView;
out vec2 vUV;
out vec3 vBarycentric;
out vec3 vReference;
flat out float vRho;
flat out float vQuality;
flat out float vFaceTint;

void main() {
  vec4 p = uView * vec4(aPosition, 1.0);
  vPositionView = p.xyz;
  vNormalView = mat3(uView) * aNormal;
  vUV = aUV;
  vReference = aReference;
  vRho = aRho;
  vQuality = aQuality;
  vFaceTint = aFaceTint;
  int corner = gl_VertexID % 3;
  vBarycentric = vec3(corner == 0, corner == 1, corner == 2);
  gl_Position = uProjection * p;
}
