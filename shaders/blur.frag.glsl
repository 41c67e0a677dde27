// Blur stage, one direction of a separable kernel, drawn twice (horizontally, then
// vertically). SSAO (seed 2.2.3): a 4-tap box, so the two draws cover the 4x4 noise tile
// and its 16 rotations average out exactly. SAAO (seed 2.3): learnopengl's 9-tap
// Gaussian. With BILATERAL, taps are weighted by their distance to the centre's
// tangent plane (common/bilateral.glsl), so AO does not bleed across depth edges.
// BLUR_MOMENTS (define, BlurPass), where the input holds K as moments (aoPackMoments) in
// a bilinear-filtered target, K is fitted to the surface key (aoFitMoments) instead of
// weighted per tap, which keeps depth edges and creases apart; unlike the weights, not a
// texel off the centre's plane whose key matches its surface's (README, Blur).
// 1: SSAO's box in one draw: four fetches at texel corners average the 4x4 box; where the
// line misfits them, its 16 texels weighed by their key.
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

#if BLUR_MOMENTS == 2
// R's length on screen, AO pixels, below which the Gaussian gives way to a 5-tap binomial
// (1 4 6 4 1) / 16: all of it under BLUR_FADE_FROM, none over BLUR_FADE_TO (BlurPass). Measured
// (320x180, SAAO 8, README Blur): on the 16 far views mean RMSE 0.1037 -> 0.0964; on corner
// R 0.03 and 0.1, city 0.05 and 0.1, rocks 0.05 (128-ray references) 0.0339 -> 0.0315.
// Before the taps moved to their texel's centre (common/occlusion.glsl): 0.1064 -> 0.0994
// and 0.0373 -> 0.0359; over 2-8 0.1009 and 0.0360, 8-32 0.0995 and 0.0359 with bunny and
// corner worse; the binomial everywhere 0.1004 (bunny 0.0396 -> 0.0450); fading to the
// raw K 0.1028 and 0.0446
#define BLUR_FADE_FROM 4.0
#endif

#if BLUR_MOMENTS == 1
// The box's misfit limit: the RMS distance of the four 2x2 blocks' mean K from the
// window's line at their mean keys, past which the texels are weighed by key. Measured
// (320x180, SSAO 32 against 128-ray references): at 0.12, 0.3 % of bunny's pixels and
// 3.5 % of city's take it (emulated on the page's raw K), and ramped in up to 1.5 times
// it, city/default's RMSE goes from 0.0582 to 0.0566 and a field of boxes 0.3 wide from
// 0.211 to 0.174, no view worse; at 0.08 (3 % and 10 %) the blur cost 3.7 ms more on
// bunny at 1280x720, against 1.3 ms at 0.12, for a mean RMSE 0.0003 lower
#define BOX_MISFIT 0.12
// the key tolerance of the weighing by key: texels whose key lies within 2 % of the centre's
#define BOX_KEY_TOLERANCE 0.02
// R's length on screen, AO pixels, below which the box gives way to the 2x2 block: all of
// it under BLUR_FADE_FROM, none over BLUR_FADE_TO (BlurPass). Measured (320x180, SSAO 32): on the
// default cameras of city, bunny, corner and rocks and the same moved 2 to 10 times as far
// out (16 views, 256-ray references) mean RMSE 0.0981 -> 0.0904, 0.0936 over 1-4; on
// corner, city and rocks with small R (128-ray references: corner R 0.03 and 0.1, city
// 0.05, rocks 0.05) 0.0307 / 0.0297 / 0.0284 / 0.0505 -> 0.0321 / 0.0257 / 0.0273 /
// 0.0433, over 1-4 0.0317 / 0.0270 / 0.0272 / 0.0443; every default camera the same
#define BLUR_FADE_FROM 2.0

// The 4x4 box's K with each texel weighed by how near its key lies to `key`: 1 - u^2 for
// u = (its key - key) / (BOX_KEY_TOLERANCE key), 0 past it and on the background (key 0)
float aoBoxByKey(vec2 uv, vec2 t, float key) {
  float sum = 0.0, wsum = 0.0;
  // a key so small that the tolerance underflows would make the centre's u 0 / 0
  float invTol = 1.0 / max(BOX_KEY_TOLERANCE * key, 1e-30);
  for (int j = 0; j < 16; j++) {
    // a texel's centre: the bilinear fetch there is the texel
    vec2 q = texture(tAO, uv + vec2(float(j & 3) - 2.0, float(j >> 2) - 2.0) * t).rg;
    float u = (q.y - key) * invTol;
    float w = max(1.0 - u * u, 0.0);
    sum += w * q.x;
    wsum += w;
  }
  // the centre's own texel weighs 1, so wsum >= 1
  return sum / wsum;
}
#endif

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
  // the centre's key: in the first draw its own texel's; in the second, whose input holds
  // the row's means, the unblurred texel's (its texel centre: a bilinear fetch there is exact)
  float key = last ? texture(tKey, vUv).g : c.g;
  // Where R covers few pixels the Gaussian (out to 4 texels) reaches past R and smears a
  // crease's dark over open surface: there it gives way to the binomial, in both draws,
  // its taps paired into two fetches at 1.2 texels (weights 4 and 1 at 1 and 2). A branch
  // that SwiftShader skips where no pixel of a group takes it (every pixel of the default
  // views at 1280x720). Without BILATERAL the report's Gaussian stays as it is
#if BILATERAL && BLUR_FADE
  float gauss = clamp((aoProjectedPixels(blurRadius, float(textureSize(tAO, 0).y), key) - BLUR_FADE_FROM) / (BLUR_FADE_TO - BLUR_FADE_FROM), 0.0, 1.0);
  if (gauss < 1.0)
    m = mix(0.375 * c + 0.3125 * (texture(tAO, vUv - 1.2 * direction) + texture(tAO, vUv + 1.2 * direction)), m, gauss);
#endif
  // the first draw writes the row's means, which the second averages down the column
  if (!last) { outAO = m; return; }
  if (aoIsBackground(key)) { outAO = aoPackBackground(); return; }
  // without BILATERAL the report's plain Gaussian: the mean
  outAO = aoPackMoments(BILATERAL == 1 ? aoFitMoments(m, key) : m.x, key);
#elif BLUR_MOMENTS == 1
  // the centre's texel holds its own key (its texel centre: a bilinear fetch there is exact)
  if (aoIsBackground(c.g)) { outAO = aoPackBackground(); return; }
  // the 4x4 box at offsets -2..1, as the separable box's two draws: four 2x2 blocks, each
  // fetched at its corner, where bilinear filtering weighs its four texels equally
  vec2 t = direction;
  vec4 b0 = texture(tAO, vUv - 1.5 * t), b1 = texture(tAO, vUv + vec2(0.5, -1.5) * t);
  vec4 b2 = texture(tAO, vUv + vec2(-1.5, 0.5) * t), b3 = texture(tAO, vUv + 0.5 * t);
  vec4 m = 0.25 * (b0 + b1 + b2 + b3);
#if BILATERAL
  float key = c.g;
  float k = aoFitMoments(m, key);
  // Where the blocks' mean K lies off the window's line, the window holds more surfaces
  // than a line in the key can fit (boxes a few pixels wide): weigh its 16 texels by
  // their key instead (aoBoxByKey). A branch that SwiftShader skips where no pixel of a
  // group takes it, so it costs only where the line misfits (README, Blur)
  vec4 off = vec4(b0.x, b1.x, b2.x, b3.x) - m.x - aoMomentsSlope(m, key) * (vec4(b0.y, b1.y, b2.y, b3.y) - m.y);
  float misfit2 = 0.25 * dot(off, off);
  // from the limit to 1.5 times it, K goes over from the line's to the texels' by key, so
  // that a pixel near the limit does not jump between the two as its input moves a little
  if (misfit2 > BOX_MISFIT * BOX_MISFIT)
    k = mix(k, aoBoxByKey(vUv, t, key), min((misfit2 - BOX_MISFIT * BOX_MISFIT) / (1.25 * BOX_MISFIT * BOX_MISFIT), 1.0));
  // Where R covers few pixels the 4x4 box reaches past R, over surfaces the pixel's rays
  // never reached, and smears the narrow dark of a crease: there it gives way to the 2x2
  // block of the pixel and its +x, +y neighbours (b3), fitted to the key the same way,
  // whose 4 of the tile's rotations SSAO's rays spread over more directions
  // (spreadRays) make up for; the pixel's own K alone was too noisy where R covers a
  // pixel or two of large planes (corner with R = 0.03: 0.0437 against the box's 0.0307)
#if BLUR_FADE
  k = mix(aoFitMoments(b3, key), k, clamp((aoProjectedPixels(blurRadius, 1.0 / t.y, key) - BLUR_FADE_FROM) / (BLUR_FADE_TO - BLUR_FADE_FROM), 0.0, 1.0));
#endif
  outAO = aoPackMoments(k, key);
#else
  // the report's plain box: the mean
  outAO = aoPackMoments(m.x, c.g);
#endif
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
