// (#version and colormap.glsl are prepended)
in vec3 vPositionView;
in vec3 vNormalView;
in vec2 vUV;
in vec3 vBarycentric;
in vec3 vReference;
flat in float vRho;
flat in float vQuality;
flat in float vFaceTint;

uniform int uMode; // 0 texture, 1 checker, 2 grid, 3 rho, 4 quasi-conformal, 5 smooth, 6 flat
uniform sampler2D uTexture;
uniform bool uHasTexture;
uniform bool uHasColor; // a material's Kd, in the texture view where it has no texture
uniform vec3 uColor;
uniform float uUVScale;
uniform float uRhoRange;
uniform bool uWireframe;
// Circles on the surface (DrawOptions::circles): uCircleCount of them, each measured on the original surface.
uniform int uCircleCount;
uniform vec3 uCircleCenter[4];
uniform float uCircleRadius[4]; // <= 0: not drawn
uniform vec3 uCircleColor[4];
uniform float uCircleFill[4];     // how much of the colour is mixed in inside
uniform float uFaceTintStrength; // > 0: faces move towards uFaceTintColor by this times their weight
uniform vec3 uFaceTintColor;
uniform float uAlpha; // < 1: a translucent surface, coloured uTint
uniform vec3 uTint;

out vec4 fragColor;

float checker(vec2 uv) {
  vec2 c = floor(uv * uUVScale);
  return mod(c.x + c.y, 2.0);
}

float gridLines(vec2 uv) {
  vec2 g = uv * uUVScale;
  vec2 w = fwidth(g) * 1.2;
  vec2 f = abs(fract(g - 0.5) - 0.5); // distance to the nearest line, in cells
  vec2 line = 1.0 - smoothstep(vec2(0.0), w, f);
  return max(line.x, line.y);
}

void main() {
  vec3 n = (uMode == 6) ? normalize(cross(dFdx(vPositionView), dFdy(vPositionView))) : normalize(vNormalView);
  if (!gl_FrontFacing && uMode != 6) n = -n;
  vec3 toEye = normalize(-vPositionView);
  if (dot(n, toEye) < 0.0) n = -n; // two-sided lighting
  float diffuse = max(dot(n, toEye), 0.0);
  float specular = pow(max(dot(reflect(-toEye, n), toEye), 0.0), 40.0);
  float light = 0.28 + 0.72 * diffuse;

  vec3 base;
  if (uMode == 0 && uHasTexture) {
    base = texture(uTexture, vUV).rgb;
  } else if (uMode == 0 && uHasColor) {
    base = uColor;
  } else if (uMode == 0 || uMode == 1) {
    base = mix(vec3(0.93, 0.91, 0.86), vec3(0.85, 0.33, 0.10), checker(vUV));
  } else if (uMode == 2) {
    base = mix(vec3(0.95, 0.95, 0.93), vec3(0.10, 0.25, 0.55), gridLines(vUV));
  } else if (uMode == 3) {
    base = spinDiverging(uRhoRange > 0.0 ? vRho / uRhoRange : 0.0);
  } else if (uMode == 4) {
    base = spinSequential((vQuality - 1.0) / 0.5);
  } else {
    base = vec3(0.72, 0.74, 0.78);
  }
  vec3 color = base * light + vec3(0.12) * specular;

  if (uWireframe) {
    vec3 d = fwidth(vBarycentric);
    vec3 a = smoothstep(vec3(0.0), d * 1.1, vBarycentric);
    float edge = 1.0 - min(min(a.x, a.y), a.z);
    color = mix(color, vec3(0.05, 0.05, 0.07), edge * 0.85);
  }
  if (uFaceTintStrength > 0.0) color = mix(color, uFaceTintColor, uFaceTintStrength * clamp(vFaceTint, 0.0, 1.0));
  for (int i = 0; i < uCircleCount; ++i) {
    if (uCircleRadius[i] <= 0.0) continue;
    // The ring where the original surface is the radius from the centre (2 pixels wide), a light tint inside.
    float d = length(vReference - uCircleCenter[i]);
    float w = max(fwidth(d), 1e-7) * 2.0;
    float ring = 1.0 - smoothstep(0.0, w, abs(d - uCircleRadius[i]));
    color = mix(color, uCircleColor[i], uCircleFill[i] * (1.0 - step(uCircleRadius[i], d)));
    color = mix(color, uCircleColor[i], ring);
  }
  if (uAlpha < 1.0) color = uTint * light + vec3(0.12) * specular;
  fragColor = vec4(color, uAlpha);
}
