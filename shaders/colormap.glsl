// Colour maps shared by the mesh and overlay shaders (prepended after the #version line).

// Diverging, zero-centred: purple (negative) - white (0) - green (positive), as the paper's Figure 2.
vec3 spinDiverging(float t) {
  t = clamp(t, -1.0, 1.0);
  vec3 negative = vec3(0.46, 0.16, 0.60);
  vec3 positive = vec3(0.10, 0.55, 0.25);
  vec3 middle = vec3(0.97, 0.97, 0.97);
  return t < 0.0 ? mix(middle, negative, pow(-t, 0.8)) : mix(middle, positive, pow(t, 0.8));
}

// Sequential for the quasi-conformal error, t in [0, 1] (Q from 1 to 1.5): white - yellow - orange - dark red.
vec3 spinSequential(float t) {
  t = clamp(t, 0.0, 1.0);
  vec3 c0 = vec3(0.98, 0.98, 0.96), c1 = vec3(0.99, 0.85, 0.30), c2 = vec3(0.93, 0.40, 0.12), c3 = vec3(0.50, 0.02, 0.10);
  if (t < 0.33) return mix(c0, c1, t / 0.33);
  if (t < 0.66) return mix(c1, c2, (t - 0.33) / 0.33);
  return mix(c2, c3, (t - 0.66) / 0.34);
}
