// Octahedral encoding of a unit vector in two coordinates (and back): the AO target
// keeps a normal in two floats, the packed G-buffer in 12 + 12 bits of an RGBA8 texel.

// The hemisphere tests are step()s (common/select.glsl), not bools.
#include "common/select.glsl"

// the lower hemisphere folded over the diagonals (its own inverse); sign() would give 0 on an axis
vec2 aoOctFold(vec2 e) {
  return (1.0 - abs(e.yx)) * (2.0 * step(0.0, e) - 1.0);
}

vec2 aoOctEncode(vec3 n) {
  vec2 e = n.xy / (abs(n.x) + abs(n.y) + abs(n.z));
  return aoSelect(aoOctFold(e), e, step(0.0, n.z));
}

vec3 aoOctDecode(vec2 e) {
  vec3 n = vec3(e, 1.0 - abs(e.x) - abs(e.y));
  n.xy = aoSelect(aoOctFold(n.xy), n.xy, step(0.0, n.z));
  // |n|_1 = 1, so n is never zero
  return n * inversesqrt(dot(n, n));
}

// A unit vector as three bytes (RGB of an RGBA8 target, each as k / 255): its octahedral
// code in 12 bits per coordinate, a step of 2 / 4095, finer than fp16's 1e-3 near 1
vec3 aoPackNormal(vec3 n) {
  // the code lies in [-1, 1]; the clamp keeps rounding from reaching 4096
  uvec2 u = uvec2(clamp(aoOctEncode(n) * 0.5 + 0.5, 0.0, 1.0) * 4095.0 + 0.5);
  return vec3(u.x >> 4, ((u.x & 15u) << 4) | (u.y >> 8), u.y & 255u) / 255.0;
}

vec3 aoUnpackNormal(vec3 rgb) {
  uvec3 b = uvec3(rgb * 255.0 + 0.5);
  uvec2 u = uvec2((b.r << 4) | (b.g >> 4), ((b.g & 15u) << 8) | b.b);
  return aoOctDecode(vec2(u) * (2.0 / 4095.0) - 1.0);
}
