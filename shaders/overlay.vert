#version 330 core
// A screen-space quad (the colour bar): corners in normalised device coordinates, t along the bar.
layout(location = 0) in vec2 aPosition;
layout(location = 1) in float aT;
out float vT;
void main() {
  vT = aT;
  gl_Position = vec4(aPosition, 0.0, 1.0);
}
