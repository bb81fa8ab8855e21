// (#version and colormap.glsl are prepended)
in vec4 vColor;
uniform float uAlphaScale; // faint where the surface hides the line
out vec4 fragColor;
void main() {
  fragColor = vec4(vColor.rgb, vColor.a * uAlphaScale);
}
