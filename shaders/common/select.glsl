// Branch-free choice between two values by a 0-or-1 factor s (a step()). SwiftShader runs
// both sides of a per-pixel test anyway, and its bool code (&&, all(), ?:) costs more than
// float arithmetic: as bools the AO stages' tap tests took the SSAO pass from 41 to 51 ms
// (bunny, 1280x720). Unlike mix(), which rounds a + (b - a) s, the result is a or b exactly.
float aoSelect(float a, float b, float s) {
  return a * (1.0 - s) + b * s;
}

vec2 aoSelect(vec2 a, vec2 b, float s) {
  return a * (1.0 - s) + b * s;
}

vec3 aoSelect(vec3 a, vec3 b, float s) {
  return a * (1.0 - s) + b * s;
}
