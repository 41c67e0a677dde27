// Geometry-aware blur weight shared by both blurs: taps off the centre's tangent plane
// (relative to R, so it is scale-invariant) or with a different normal count less,
// background taps not at all. A tap's surface comes with its K in the AO target
// (aoPack), so a tap is one fetch.
// Needs common/gbuffer.glsl.
// BILATERAL (define, like RANGE_TEST): 1 for these weights, 0 for the report's plain blur
uniform float blurRadius;   // R, world units

// The centre's tangent plane (point p, normal n) seen along the line uv + t dir: a view
// position is affine in t and in its depth d (aoViewPosition), so a tap's signed distance
// to the plane is c.x + t c.y + d (c.z + t c.w), with no unprojection per tap.
vec4 aoPlaneAlong(vec2 uv, vec2 dir, vec3 p, vec3 n) {
  vec3 a0 = aoViewPosition(uv, 0.0), a1 = aoViewPosition(uv + dir, 0.0);
  vec3 b0 = aoViewPosition(uv, 1.0) - a0, b1 = aoViewPosition(uv + dir, 1.0) - a1;
  return vec4(dot(a0 - p, n), dot(a1 - a0, n), dot(b0, n), dot(b1 - b0, n));
}

// weight of the AO texel `tap` (aoPack) t texels along the plane's line: its distance to
// the plane, and its normal against the centre's n; the background counts not at all
float aoBlurWeight(vec4 plane, vec3 n, float invTol, float t, vec4 tap) {
#if BILATERAL
  if (aoIsBackground(tap.g)) return 0.0;
  return aoSurfaceWeight(abs(plane.x + t * plane.y + tap.g * (plane.z + t * plane.w)), invTol, n, tap);
#else
  return 1.0;
#endif
}

// 1 / the distance scale of the weights; R = 0 would divide by zero, so the scale is at
// least 1e-3 of the depth, and a far plane still blurs as one surface
float aoBlurInvTolerance(float depth) {
  return 1.0 / max(0.25 * blurRadius, 1e-3 * depth);
}
