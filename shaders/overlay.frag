// (#version and colormap.glsl are prepended)
in float vT;
uniform int uMode; // 3 rho (t in [-1, 1]), 4 quasi-conformal (t in [0, 1])
out vec4 fragColor;
void main() {
  vec3 c = uMode == 3 ? spinDiverging(vT) : spinSequential(vT);
  fragColor = vec4(c, 1.0);
}
