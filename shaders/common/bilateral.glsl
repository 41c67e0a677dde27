// Geometry-aware blur weight shared by both blurs: taps off the centre's tangent plane
// (relative to R, so it is scale-invariant) or with a different normal count less;
// background taps not at all. Needs common/gbuffer.glsl.
uniform bool bilateral;
uniform float blurRadius;   // R, world units

float aoBlurWeight(vec3 p, vec3 n, vec2 uv) {
  if (!bilateral) return 1.0;
  vec4 s = aoSurface(uv);
  if (aoIsBackground(s.w)) return 0.0;
  vec3 q = aoViewPosition(uv, s.w);
  float plane = abs(dot(q - p, n));
  // R = 0 would divide by zero; fall back to a tolerance relative to depth, above the
  // 2.5e-4 z rounding of an fp16 depth (s.w), so a far plane still blurs as one surface
  float tol = max(0.25 * blurRadius, 1e-3 * -p.z);
  return exp(-plane / tol) * max(dot(n, s.xyz), 0.0);
}
