// The per-sample test of hemisphere-kernel SSAO (learnopengl, the seed's base), used by
// both SSAO and SAAO. Needs common/gbuffer.glsl.
#include "common/adaptive.glsl"
#include "common/unroll.glsl"
#include "common/layers.glsl"
uniform sampler2D tNoise;   // 4x4 RGBA32F rotation vectors in the tangent plane
uniform vec2 noiseScale;    // AO target size / 4, so one noise texel is one pixel
uniform float bias;         // fraction of R
uniform float thickness;    // the thickness test's depth of a surface, fraction of R
uniform int steps;          // taps per kernel direction, marched out to the kernel length
// RANGE_TEST (define): 1 for the seed's learnopengl test instead of the thickness test; a
// define, since a uniform's untaken branch still ran per tap (12-20 % of the SSAO pass)
// BACK_LAYER (define, state backdepth): tDepth holds the back layer in .g and .b too (the
// back face behind the surface, the front face behind that: DepthDownsamplePass), and the
// thickness test ends a surface at the one and begins a hidden solid at the other

// What an AO stage writes for its pixel: with AO_MOMENTS (define, OcclusionPass) K as
// moments keyed by its surface, for the blurs over moments (blur.frag.glsl,
// BLUR_MOMENTS), else K with its surface (aoPack)
vec4 aoOutput(float k, float depth, vec3 n) {
#if AO_MOMENTS
  return aoPackMoments(k, aoSurfaceKey(depth, n));
#else
  return aoPack(k, depth, n);
#endif
}

// Gram-Schmidt frame around n, rotated by the noise vector r.
mat3 aoTangentFrame(vec3 n, vec3 r) {
  vec3 t = r - n * dot(r, n);
  // r parallel to n (grazing surface, n in the view xy plane) leaves t = 0 and normalize() NaN: use another axis
  // (chosen by step()s, not an if: common/select.glsl)
  vec3 other = aoSelect(cross(n, vec3(0.0, 0.0, 1.0)), cross(n, vec3(0.0, 1.0, 0.0)), step(0.999, abs(n.z)));
  t = normalize(aoSelect(t, other, 1.0 - step(1e-6, dot(t, t))));
  return mat3(t, cross(n, t), n);
}

mat3 aoNoiseFrame(vec2 uv, vec3 n) {
  return aoTangentFrame(n, texture(tNoise, uv * noiseScale).xyz);
}

// Taps per ray of this pixel (aoSteps). Unrolled (AO_UNROLL), every pixel takes all
// `steps`: the code is unrolled only then (OcclusionPass.fullTaps), so no tap count is
// computed per pixel and no tap weighed by it
int aoRayTaps(float depth) {
#if AO_UNROLL
  return steps;
#else
  return aoSteps(depth, steps);
#endif
}

// This pixel's place in the 4x4 tile, 0..15: the row of a kernel that differs per place
int aoTilePlace() {
  ivec2 q = ivec2(gl_FragCoord.xy) & 3;
  return q.x + 4 * q.y;
}

// aoSlopeAt (common/gbuffer.glsl) on the AO target. A tap's nearest-texel depth can lie
// up to half a step in front of it.
float aoSlope(vec3 p, vec3 n) {
  return aoSlopeAt(p, n, viewHeight);
}

// The depth change per AO pixel (x, y) of the plane through p with normal n, at a point of
// it whose linear depth is w: this times w^2 for a perspective camera (depth = n.p / n.r
// along the view ray r = view position / depth), as it is for an orthographic one
vec2 aoPlaneStep(vec3 p, vec3 n, vec2 texels) {
  mat4 P = cameraProjectionMatrix;
  // view units per AO pixel at unit depth (perspective) or at any depth (orthographic)
  vec2 unit = 2.0 / (vec2(P[0][0], P[1][1]) * texels);
  // a plane seen edge-on has an unbounded depth step: capped as aoSlopeAt (AO_MIN_COS)
  float c = AO_MIN_COS;
  if (cameraOrtho) return n.xy * unit / max(n.z, c);
  return -n.xy * unit / min(dot(n, p), -c * length(p));
}

// What the taps of one pixel's rays share, set up once per pixel (aoMarch), since
// SwiftShader hoists nothing out of the ray and tap loops. A tap is stepped in
// h = (x w, y w, w, depth): x and y in AO-target pixels times the clip w, and the linear
// depth, all linear in the view position, so a tap costs one divide and no matrix.
struct AoMarch {
  mat3x4 toH;        // a view-space offset's change of h
  vec4 h;            // the pixel's own h
  vec2 texels;       // AO target size, pixels
  vec2 invTexels;
  vec2 centre;       // the pixel's own texel's centre
  float front;       // the thickness test's near side: d < depth front - frontBias
  float frontBias;
  vec2 plane;        // aoPlaneStep of the pixel's tangent plane: its depth step per AO pixel, per depth^2 for a perspective camera
  float biasR;       // bias R
  float thick;       // thickness R: how far behind its surface the buffer's geometry is taken to reach
  float pDepth;
  float scale;       // R / taps: a kernel direction's step
  int taps;
};

// p, n: the pixel's surface; taps: per ray (aoRayTaps)
AoMarch aoMarch(vec3 p, float depth, vec3 n, int taps) {
  AoMarch m;
  float slope = aoSlope(p, n);
  m.texels = noiseScale * 4.0;
  m.invTexels = 1.0 / m.texels;
  m.centre = gl_FragCoord.xy;
  mat4 P = cameraProjectionMatrix;
  vec4 w = vec4(P[0][3], P[1][3], P[2][3], P[3][3]);
  // the projection's rows: clip x and y to pixels times w are 0.5 size (clip + w); depth = -z
  mat4 toH = transpose(mat4(
    0.5 * m.texels.x * (vec4(P[0][0], P[1][0], P[2][0], P[3][0]) + w),
    0.5 * m.texels.y * (vec4(P[0][1], P[1][1], P[2][1], P[3][1]) + w),
    w, vec4(0.0, 0.0, -1.0, 0.0)));
  m.toH = mat3x4(toH);
  m.h = toH * vec4(p, 1.0);
  // The buffer's surface must lie in front of the tap by the bias. A tap reads its nearest
  // texel, whose depth on a tilted plane lies up to 0.7 of a pixel's depth step (half a
  // texel on each axis) off the plane's under the tap: at bias 0, acne where taps lie just
  // above the pixel's plane, as SAAO's low elevations do (a quarter step in front was
  // allowed for; the open floor of stress 2 still read K 0.5 at 13 pixels before the
  // blur). So each tap is moved along the pixel's plane to its texel's centre
  // (aoSampleOcclusion: receiver-plane depth bias), and an eighth of a step stays for the
  // curvature that moving misses. Measured at 320x180 on 16 views near and far, mean RMSE
  // SSAO 32 0.0904 -> 0.0876, SAAO 8 0.1064 -> 0.1037 (a quarter step: 0.0880, 0.1043;
  // none: 0.0889, 0.1031). The slope is per unit depth for a perspective camera, absolute
  // for an orthographic one
  m.biasR = bias * radius;
  m.thick = thickness * radius;
  m.front = cameraOrtho ? 1.0 : 1.0 - 0.125 * slope;
  m.frontBias = m.biasR + (cameraOrtho ? 0.125 * slope : 0.0);
  m.plane = aoPlaneStep(p, n, m.texels);
  m.pDepth = depth;
  m.taps = taps;
  // taps is 0 where R covers under a pixel (no ray runs then): keep the divide finite
  m.scale = radius / float(max(taps, 1));
  return m;
}

// The thickness test's window: a buffer surface at depth `surface`, taken to be `reach`
// deep, holds the tap at h when max(h.w - reach, 0) < surface < h.w front - frontBias
// (the bias, aoMarch). The background (depth 0) never does
float aoInSolid(AoMarch m, vec4 h, float surface, float reach) {
  return (1.0 - step(surface, max(h.w - reach, 0.0))) * (1.0 - step(h.w * m.front - m.frontBias, surface));
}

// Occlusion by the depth buffer of the tap at h (AoMarch). Returns (occlusion in [0, 1],
// weight): weight 0 for a tap that has no data (off screen, or in the pixel's own
// texel), which is then left out of the average. One return, no early ones: SwiftShader
// runs every path with its lanes masked anyway. The tests are step()s multiplied, not
// bools (common/select.glsl): K the same, the SSAO pass 51 -> 41 ms (bunny, 1280x720).
// stride: the least depth a solid is taken to reach behind its front (the back layer's use)
vec2 aoSampleOcclusion(AoMarch m, vec4 h, float stride) {
  // a tap on the camera plane (w = 0) would divide by zero: NaN texture coordinates
  vec2 px = h.xy * (1.0 / max(h.z, 1e-20));
  vec2 uv = px * m.invTexels;
  // the tap moved along the pixel's plane to the centre of the texel it reads (aoMarch),
  // where the buffer's depth is the plane's: not up to 0.7 of a step in front of the tap
  float atCentre = dot(m.plane, 0.5 - fract(px)) * (cameraOrtho ? 1.0 : h.w * h.w);
  vec4 hc = vec4(h.xyz, h.w + atCentre);
#if BACK_LAYER
  // the buffer's surface, the back face behind it that ends its solid, and the front face
  // behind that, of a solid hidden behind, 0 for none (DepthDownsamplePass). The surface
  // reaches back to its back face, if nearer than thickness R; but at least a stride
  // (aoRayOcclusion): a ray through a solid thinner than its taps' spacing has no tap
  // inside it, and its next tap may lie far behind the solid's front where the solid is
  // seen obliquely (plates 0.01 thick standing on stress-thin's floor: RMSE 0.021 without
  // the back layer, with it 0.043 for a stride of one tap's depth step, 0.029 / 0.015 /
  // 0.014 for one / two / four taps' length; 320x180, SSAO 32)
  vec3 layers = texture(tDepth, uv).rgb;
  float d = layers.x;
  // a back face or a sheet (common/layers.glsl)
  float reach = aoLayerReach(d, layers.y, layers.z, m.thick, stride);
  // past it, the hidden solid's front (layers.z) is taken to be thickness R deep, as the
  // buffer's surface is without a back layer (none: depth 0, which holds no tap)
  float hidden = aoInSolid(m, hc, layers.z, m.thick);
#else
  float d = aoDepth(uv);
  float reach = m.thick;
  float hidden = 0.0;
#endif
  // A tap on or behind the camera plane (w <= 0) has no screen position. Off-screen taps
  // would read clamped edge texels and darken the border: no data. A tap in this pixel's
  // own texel re-reads this pixel's depth, which on a tilted plane lies in front of the
  // tap's true surface point: self-occlusion acne, so no data either
  vec2 fromOwn = abs(px - m.centre);
  float data = (1.0 - step(h.z, 1e-20)) * aoOnScreenFactor(uv) * step(0.5, max(fromOwn.x, fromOwn.y));
#if RANGE_TEST
  // learnopengl: in front of the tap, faded by how far the occluder is from the pixel;
  // a zero depth difference would divide by zero; the background (depth 0) never occludes
  float range = smoothstep(0.0, 1.0, radius / max(abs(m.pDepth - d), 1e-6 * m.pDepth));
  float occ = step(d, h.w - m.biasR) * aoGeometryFactor(d) * range;
#else
  // thickness: the buffer's surface lies in front of the tap (by the bias), and it is
  // taken to be `thickness` R thick (1 by default; with the back layer, as reached above),
  // so a surface further in front passes in front of the tap, not through it (aoInSolid)
  float occ = max(aoInSolid(m, hc, d, reach), hidden);
#endif
  return data * vec2(occ, 1.0);
}

// m.taps taps along a ray: direction d, whose length l <= 1 scales the reach, tapped at
// l R k / taps for k = 1..taps. The ray is occluded if any tap is: a tap behind the depth
// buffer means the segment from p crossed a surface, and the nearer taps catch thin
// occluders that the segment leaves again.
// With AO_UNROLL (define, OcclusionPass) the taps are straight-line code, AO_TAP_CODE
// (unrollCalls) of them: the ray's `steps` taps, which every pixel then takes (aoRayTaps),
// so K is the loop's.
vec2 aoRayOcclusion(AoMarch m, vec3 d) {
  vec4 step = m.toH * (d * m.scale);
  // four taps' length: a tap past a thin solid within it counts as through it (aoSampleOcclusion)
  float stride = 4.0 * length(d) * m.scale;
  vec4 h = m.h;
  vec2 ray = vec2(0.0);
#if AO_UNROLL
#define AO_TAP(K) h += step; ray = max(ray, aoSampleOcclusion(m, h, stride));
  AO_TAP_CODE
#else
  for (int k = 0; k < m.taps; k++) {
    h += step;
    ray = max(ray, aoSampleOcclusion(m, h, stride));
  }
#endif
  return ray;
}
