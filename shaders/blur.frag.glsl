// Blur stage, one direction of a separable kernel, drawn twice (horizontally, then
// vertically). SSAO (seed 2.2.3): a 4-tap box, so the two draws cover the 4x4 noise tile
// and its 16 rotations average out exactly. SAAO (seed 2.3): learnopengl's 9-tap
// Gaussian. With BILATERAL, taps are weighted by their distance to the centre's
// tangent plane (common/bilateral.glsl), so AO does not bleed across depth edges.
// BLUR_MOMENTS (define, BlurPass), where the input holds K as moments (aoPackMoments) in
// a bilinear-filtered target, K is fitted to the surface key (aoFitMoments) instead of
// weighted per tap, which keeps depth edges and creases apart; unlike the weights, not a
// texel off the centre's plane whose key matches its surface's (README, Blur).
// 1: SSAO's box in one draw: four fetches at texel corners average the 4x4 box.
// 2: the separable kernel over the moments, which are linear, so the two draws give the
// 2D kernel's means, fitted once at the centre's key in the second draw.
#include "common/gbuffer.glsl"
#include "common/bilateral.glsl"
#include "common/unroll.glsl"

uniform sampler2D tAO;
uniform sampler2D tKey;   // BLUR_MOMENTS 2, second draw: the unblurred moments, for the centre's own key
uniform vec2 direction;   // one texel along x or y; with BLUR_MOMENTS 1 one texel along both
// BLUR_LAST (define, BlurPass.render): 1 in the second draw, which writes moments for the
// upsample (aoPackMoments); the first writes aoPack (BLUR_MOMENTS 2: the row's means). As a
// uniform, the first draw ran the second's key fetch and fit too (SwiftShader runs both sides)
#define last (BLUR_LAST == 1)
// the kernel (defines, BlurPass): BLUR_TAPS taps off the centre at BLUR_OFFSETS texels
// along `direction`, weighing BLUR_WEIGHTS, and the centre's weight BLUR_CENTRE; the taps
// as straight-line code, BLUR_TAP_CODE (unrollCalls) repeating BLUR_TAP(i)
const float offsets[BLUR_TAPS] = BLUR_OFFSETS;
const float weights[BLUR_TAPS] = BLUR_WEIGHTS;

in vec2 vUv;
layout(location = 0) out vec4 outAO;

void main() {
  vec4 c = texture(tAO, vUv);
#if BLUR_MOMENTS == 2
#if BILATERAL
  // the background's texels stay open (the key 0 apart from every surface's, which the fit
  // keeps apart); the plain Gaussian blurs the whole row, background included
  if (aoIsBackground(c.g)) { outAO = aoPackBackground(); return; }
#endif
  // the kernel's weights sum to 1, so m is the weighted mean of the moments
  vec4 m = BLUR_CENTRE * c;
#define BLUR_TAP(I) m += weights[I] * texture(tAO, vUv + direction * offsets[I]);
  BLUR_TAP_CODE
  // the first draw writes the row's means, which the second averages down the column
  if (!last) { outAO = m; return; }
  // the centre's texel of the input holds its own key (its texel centre: a bilinear fetch there is exact)
  float key = texture(tKey, vUv).g;
  if (aoIsBackground(key)) { outAO = aoPackBackground(); return; }
  // without BILATERAL the report's plain Gaussian: the mean
  outAO = aoPackMoments(BILATERAL == 1 ? aoFitMoments(m, key) : m.x, key);
#elif BLUR_MOMENTS == 1
  // the centre's texel holds its own key (its texel centre: a bilinear fetch there is exact)
  if (aoIsBackground(c.g)) { outAO = aoPackBackground(); return; }
  // the 4x4 box at offsets -2..1, as the separable box's two draws: four 2x2 blocks, each
  // fetched at its corner, where bilinear filtering weighs its four texels equally
  vec2 t = direction;
  vec4 m = 0.25 * (texture(tAO, vUv - 1.5 * t) + texture(tAO, vUv + vec2(0.5, -1.5) * t)
    + texture(tAO, vUv + vec2(-1.5, 0.5) * t) + texture(tAO, vUv + 0.5 * t));
  // without BILATERAL the report's plain box: the mean
  outAO = aoPackMoments(BILATERAL == 1 ? aoFitMoments(m, c.g) : m.x, c.g);
#else
#if BILATERAL
  if (aoIsBackground(c.g)) { outAO = aoPackBackground(); return; }
#endif
  vec3 n = aoOctDecode(c.ba);
  vec4 plane = aoPlaneAlong(vUv, direction, aoViewPosition(vUv, c.g), n);
  float invTol = aoBlurInvTolerance(c.g);
  float sum = BLUR_CENTRE * c.r, wsum = BLUR_CENTRE;
#define BLUR_TAP(I) { vec4 t = texture(tAO, vUv + direction * offsets[I]); float w = weights[I] * aoBlurWeight(plane, n, invTol, offsets[I], t); sum += w * t.r; wsum += w; }
  BLUR_TAP_CODE
  // the centre's weight keeps wsum > 0; its surface goes on with the blurred K
  float k = sum / wsum;
  outAO = last ? aoPackMoments(k, aoSurfaceKey(c.g, n)) : vec4(k, c.gba);
#endif
}
