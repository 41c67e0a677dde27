// G-buffer access shared by the AO, blur and lighting stages.
// tDepth: R32F linear view depth (distance along -z), 0 = background.
// tNormal: view-space unit normal facing the camera: packed in RGBA8 (normalPacked,
// common/octahedral.glsl), else in the xyz of a float target.
#include "common/octahedral.glsl"
uniform sampler2D tDepth;
uniform sampler2D tNormal;
uniform mat4 cameraProjectionMatrix;
uniform vec4 viewRay;   // uv -> view xy per unit depth (orthographic: per unit): xy = uv * viewRay.xy + viewRay.zw
// NORMAL_PACKED, CAMERA_ORTHO (defines, 0 or 1, FullscreenPass.draw sets them from
// GeometryPass's uniforms of those names): the normal target is packed RGBA8, the camera
// orthographic. As uniform bools their both-sided selects cost, at 1280x720 on
// SwiftShader, the lighting about 5 ms and SSAO's pass at 4 taps 3 ms (bunny)
#define normalPacked (NORMAL_PACKED == 1)
#define cameraOrtho (CAMERA_ORTHO == 1)

float aoDepth(vec2 uv) {
  return texture(tDepth, uv).r;
}

// The back layer's 1/z pair (GeometryPass.renderBack) as linear depths, 0 (none) kept 0:
// max() keeps the divide finite
vec2 aoBackDepths(vec2 inv) {
  return step(1e-30, inv) / max(inv, vec2(1e-30));
}

// background pixels hold depth 0 (the clear value); no geometry, no AO
bool aoIsBackground(float depth) {
  return depth <= 0.0;
}

// aoIsBackground's complement as a factor, 1 on geometry, 0 on the background: a step(),
// not a bool, for the AO stages' per-tap code (common/select.glsl)
float aoGeometryFactor(float depth) {
  return 1.0 - step(depth, 0.0);
}

// the unprojection is affine in uv (src/viewRay.ts), so no matrix per call
vec3 aoViewPosition(vec2 uv, float depth) {
  vec2 xy = uv * viewRay.xy + viewRay.zw;
  return vec3(cameraOrtho ? xy : xy * depth, -depth);
}

// a zero normal would make normalize() return NaN; point it at the camera instead
vec3 aoUnitNormal(vec3 n) {
  return dot(n, n) > 1e-12 ? normalize(n) : vec3(0.0, 0.0, 1.0);
}

// The G-buffer texel under uv, picked the same way for every format. A half-resolution
// AO pixel's centre lies on a corner of four texels, and nearest sampling rounded there
// to different texels for RGBA8 and R32F: the normal of another surface than the depth
// copy's at edges (mean |dK| 1e-2 on city at 320x180)
ivec2 aoGBufferTexel(vec2 uv) {
  return ivec2(uv * vec2(textureSize(tNormal, 0)));
}

// a normal target's texel as a vector: decoded where packed, else the float xyz
vec3 aoDecodeNormal(vec4 t) {
  return normalPacked ? aoUnpackNormal(t.rgb) : t.xyz;
}

// the normal under uv as the target holds it
vec3 aoStoredNormal(vec2 uv) {
  return aoDecodeNormal(texelFetch(tNormal, aoGBufferTexel(uv), 0));
}

// the unit normal under uv (the packed code decodes to one already)
vec3 aoNormal(vec2 uv) {
  vec3 n = aoStoredNormal(uv);
  return normalPacked ? n : aoUnitNormal(n);
}

// A length at a linear depth, in pixels of a target `height` pixels high
float aoProjectedPixels(float len, float height, float depth) {
  // depth 0 is the background; keep the divide finite
  return len * cameraProjectionMatrix[1][1] * 0.5 * height / (cameraOrtho ? 1.0 : max(depth, 1e-20));
}

// A surface seen edge-on has an unbounded depth step: it is capped at 83 degrees from the
// view, tan 8 (aoSlopeAt), cos 0.124 = 1 / sqrt(1 + 8^2) to three digits (aoPlaneStep)
#define AO_MAX_TAN 8.0
#define AO_MIN_COS 0.124

// Depth step between neighbouring pixels on the plane (p, n), for a target `height`
// pixels high, divided by the depth for a perspective camera (times a depth gives the
// step there; an orthographic camera uses it as it is)
float aoSlopeAt(vec3 p, vec3 n, float height) {
  vec3 v = cameraOrtho ? vec3(0.0, 0.0, 1.0) : normalize(-p);
  float c = abs(dot(n, v));
  // edge-on: capped (AO_MAX_TAN); max() keeps the divide finite
  float tanTheta = min(sqrt(max(1.0 - c * c, 0.0)) / max(c, 1e-3), AO_MAX_TAN);
  return tanTheta * 2.0 / (cameraProjectionMatrix[1][1] * height);
}

// clip-space position of a view-space point
vec4 aoClip(vec3 p) {
  return cameraProjectionMatrix * vec4(p, 1.0);
}

// clip-space position to texture coordinates
vec2 aoClipToUv(vec4 clip) {
  // a point on or behind the camera plane (w <= 0) has no screen position: report it off screen
  return clip.w > 1e-20 ? clip.xy / clip.w * 0.5 + 0.5 : vec2(-1.0);
}

// view-space point to texture coordinates
vec2 aoProject(vec3 p) {
  return aoClipToUv(aoClip(p));
}

// uv in [0, 1]^2, as a factor, 1 or 0: a step(), not bools, for the AO stages' per-tap
// code (common/select.glsl)
float aoOnScreenFactor(vec2 uv) {
  vec2 fromMiddle = abs(uv - 0.5);
  return step(max(fromMiddle.x, fromMiddle.y), 0.5);
}

// the same test as a bool, for code that branches on it
bool aoOnScreen(vec2 uv) {
  return aoOnScreenFactor(uv) > 0.5;
}

// How much a neighbour's AO texel `tap` (aoPack) counts for a surface with normal n:
// less the farther it lies from that surface's tangent plane (dist, on the scale
// tol = 1 / invTol) and the more its normal turns away; the blur's weights and SAAO's
// gather share it. (1 - x/2)^2 follows exp(-x) to second order and is 0 from x = 2 on;
// it took the box blur's two draws from 19.3-21.3 to 18.4-19.6 ms at 640x360 (bunny,
// corner), with the same RMSE to 1e-4 on the benchmark's six views
float aoSurfaceWeight(float dist, float invTol, vec3 n, vec4 tap) {
  float w = max(1.0 - 0.5 * dist * invTol, 0.0);
  return w * w * max(dot(n, aoOctDecode(tap.ba)), 0.0);
}

// What the AO stages write: K, the linear depth of the surface it was computed for
// (0 = background) and that surface's normal, so the blur and the upsample weigh AO
// texels by their surface from the AO target alone, one fetch per tap
vec4 aoPack(float k, float depth, vec3 n) {
  return vec4(k, depth, aoOctEncode(n));
}

// The surface a moments texel (aoPackMoments) is keyed by: the linear depth, scaled by up
// to 15 % with the normal. Two surfaces at one depth with different normals (a crease, a
// convex edge) get different keys, which the fit of K to the key (aoFitMoments) tells
// apart as it tells depth edges apart; on a plane the key is proportional to the depth,
// so K still fits as a line there. Depth 0 (the background) keys 0. Measured with the
// one-draw blur (blur.frag.glsl, BLUR_MOMENTS), 320x180: city/default RMSE 0.0562 keyed
// by depth alone, 0.0488 keyed so (the separable bilateral blur 0.0496)
float aoSurfaceKey(float depth, vec3 n) {
  return depth * (1.0 + 0.1 * (n.x + 0.5 * n.y));
}

// K, its surface's key (aoSurfaceKey) and their products, whose means over texels (one
// bilinear fetch averages four) fit K as a linear function of the key
vec4 aoPackMoments(float k, float key) {
  return vec4(k, key, k * key, key * key);
}

// depth scale under which the fit counts keys as one surface, relative to the key. Measured
// (contract.spec, half-res against full-res K, city at 320x180): mean |dK| on edge / flat
// pixels 0.0435 / 0.0304 at 0.02, 0.0415 / 0.0286 at 0.01, 0.0408 / 0.0278 at 0.005,
// 0.0406 / 0.0280 at 0.0025; the four-texel upsample 0.0406 / 0.0294
#define MOMENT_FIT 0.005

// The slope of aoFitMoments' least-squares line, fitted with the tolerance of key x
float aoMomentsSlope(vec4 m, float x) {
  // rounding can leave E[x^2] - E[x]^2 below zero
  float variance = max(m.w - m.y * m.y, 0.0);
  float e = MOMENT_FIT * x;
  // a key so small that e^2 underflows would divide by zero
  return (m.z - m.x * m.y) / max(variance + e * e, 1e-30);
}

// K at key x from the means m of aoPackMoments texels: the least-squares line through them
// (two surfaces, as at an edge or a silhouette on the background, K 1 at key 0, are fitted
// exactly, so neither bleeds into the other); keys within a few MOMENT_FIT of each other
// count as one surface, whose K is averaged
float aoFitMoments(vec4 m, float x) {
  // past the texels' keys the line leaves K's range
  return clamp(m.x + aoMomentsSlope(m, x) * (x - m.y), 0.0, 1.0);
}

// the background's AO texel: open, depth and key 0 (as aoPack and as aoPackMoments)
vec4 aoPackBackground() {
  return vec4(1.0, 0.0, 0.0, 0.0);
}
