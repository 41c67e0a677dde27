// SAAO stage (seed 2.3): separable approximation of ambient occlusion, Huang, Boubekeur,
// Ritschel, Hollander, Eisemann, EG 2011 short paper. Pass X (SAAO_PASS 0) estimates
// the visibility of one slice, the plane of the per-pixel tangent t and the normal.
// Pass Y (SAAO_PASS 1) estimates the orthogonal slice (bitangent b and normal) and,
// with GATHER, transports the X result from the pixels its samples land on, so
// N + N fetches cover an N x N footprint. Without it, Y averages only its own pixel's X
// (the seed's cross-shaped variant). K goes out as aoOutput (common/occlusion.glsl)
// writes it: as moments in pass Y only, where fp32 filters (SAAOPass). With AO_UNROLL the
// rays and taps are straight-line code (OcclusionPass.update).
#include "common/gbuffer.glsl"
#include "common/occlusion.glsl"

uniform sampler2D tAxisKernel;  // rays x 16 texels (t, z): along the axis, along the normal; row = place in the 4x4 tile (aoTilePlace)
uniform int kernelSize;
uniform sampler2D tAOx;
// GATHER (define, like RANGE_TEST): 1 to transport X in pass Y

in vec2 vUv;
layout(location = 0) out vec4 outAO;

// Ray i of this pixel's slice (its kernel row for the tile place): its occlusion into
// sum, and in pass Y with GATHER the X result at its end into kx, by weight kxWeight
void saaoRay(int i, int place, vec3 axis, vec3 p, vec3 n, AoMarch march, inout vec2 sum, inout float kx, inout float kxWeight) {
  vec2 tz = texelFetch(tAxisKernel, ivec2(i, place), 0).xy;
  vec3 dir = axis * tz.x + n * tz.y;
  // a sample pointing into the surface tests the inside of the object: flip it out
  // (step()s, not bools, here and below: common/select.glsl)
  dir *= 2.0 * step(0.0, dot(dir, n)) - 1.0;
  sum += aoRayOcclusion(march, dir);
#if SAAO_PASS == 1 && GATHER
  // transport from where the ray ends: X's texel there carries its surface (aoPack)
  vec2 uv = aoProject(p + dir * radius);
  vec4 x = texture(tAOx, uv);
  // transport X only from on-screen geometry (depth > 0) near this pixel's tangent plane
  float there = aoOnScreenFactor(uv) * aoGeometryFactor(x.g);
  vec3 q = aoViewPosition(uv, x.g);
  // plane tolerance R/2; R = 0 would divide by zero, so at least 1e-4 of the depth
  float w = there * aoSurfaceWeight(abs(dot(q - p, n)), 1.0 / max(0.5 * radius, 1e-4 * march.pDepth), n, x);
  kx += w * x.r;
  kxWeight += w;
#endif
}

void main() {
#if SAAO_PASS == 1
  // pass Y takes its surface from its own X texel (same size), which carries it (aoPack):
  // one fetch instead of the depth's, the normal's and its decode (the pass 20.0 -> 17.3 ms
  // on corner, 11.1 -> 9.7 on city, 1280x720, 6 rounds; K within 1e-4)
  vec4 own = texelFetch(tAOx, ivec2(gl_FragCoord.xy), 0);
  float depth = own.g;
  if (aoIsBackground(depth)) { outAO = aoPackBackground(); return; }
  vec3 n = aoOctDecode(own.ba);
#else
  float depth = aoDepth(vUv);
  if (aoIsBackground(depth)) { outAO = aoPackBackground(); return; }
  vec3 n = aoNormal(vUv);
#endif
  vec3 p = aoViewPosition(vUv, depth);
  mat3 tbn = aoNoiseFrame(vUv, n);
  vec3 axis = SAAO_PASS == 0 ? tbn[0] : tbn[1];
  vec2 sum = vec2(0.0);
  float kx = 0.0, kxWeight = 0.0;
  int rays = (kernelSize + steps - 1) / steps;
  int perRay = aoRayTaps(depth);
  AoMarch march = aoMarch(p, depth, n, perRay);
  int place = aoTilePlace();
#if AO_UNROLL
  // the rays' AO_RAY_CODE (unrollCalls): all of them, as straight-line code
#define AO_RAY(I) saaoRay(I, place, axis, p, n, march, sum, kx, kxWeight);
  AO_RAY_CODE
#else
  for (int i = 0; i < rays && perRay > 0; i++) saaoRay(i, place, axis, p, n, march, sum, kx, kxWeight);
#endif
  // every tap off screen: no information, call it open rather than divide by zero
  float k = sum.y > 0.0 ? 1.0 - sum.x / sum.y : 1.0;
#if SAAO_PASS == 1
  float kxAll = (own.r + kx) / (1.0 + kxWeight);
  k = 0.5 * (k + kxAll);
#endif
  outAO = aoOutput(k, depth, n);
}
