// The per-sample test of hemisphere-kernel SSAO (learnopengl, the seed's base), used by
// both SSAO and SAAO. Needs common/gbuffer.glsl.
#include "common/adaptive.glsl"
uniform sampler2D tNoise;   // 4x4 RGBA32F rotation vectors in the tangent plane
uniform vec2 noiseScale;    // AO target size / 4, so one noise texel is one pixel
uniform float bias;         // fraction of R
uniform int steps;          // taps per kernel direction, marched out to the kernel length
// RANGE_TEST (define): 1 for the seed's learnopengl test instead of the thickness test; a
// define, since a uniform's untaken branch still ran per tap (12-20 % of the SSAO pass)

// Gram-Schmidt frame around n, rotated by the noise vector r.
mat3 aoTangentFrame(vec3 n, vec3 r) {
  vec3 t = r - n * dot(r, n);
  // r parallel to n (grazing surface, n in the view xy plane) leaves t = 0 and normalize() NaN: use another axis
  if (dot(t, t) < 1e-6) t = abs(n.z) < 0.999 ? cross(n, vec3(0.0, 0.0, 1.0)) : cross(n, vec3(0.0, 1.0, 0.0));
  t = normalize(t);
  return mat3(t, cross(n, t), n);
}

mat3 aoNoiseFrame(vec2 uv, vec3 n) {
  return aoTangentFrame(n, texture(tNoise, uv * noiseScale).xyz);
}

// This pixel's place in the 4x4 tile, 0..15: the row of a kernel that differs per place
int aoTilePlace() {
  ivec2 q = ivec2(gl_FragCoord.xy) & 3;
  return q.x + 4 * q.y;
}

// Depth step between neighbouring pixels on the plane (p, n), divided by the depth for a
// perspective camera (times the tap's depth gives the step there; an orthographic camera
// uses it as it is). A tap's nearest-texel depth can lie up to half a step in front of it.
float aoSlope(vec3 p, vec3 n) {
  vec3 v = cameraOrtho ? vec3(0.0, 0.0, 1.0) : normalize(-p);
  float c = abs(dot(n, v));
  // a surface seen edge-on has an unbounded depth step: cap tan(theta) at 8 (83 degrees)
  float tanTheta = min(sqrt(max(1.0 - c * c, 0.0)) / max(c, 1e-3), 8.0);
  return tanTheta * 2.0 / (cameraProjectionMatrix[1][1] * viewHeight);
}

// Occlusion by the depth buffer of a sample point at linear depth sDepth and clip
// position `clip`, for a pixel at depth pDepth (texel `own` of a target `texels` in
// size). Returns (occlusion in [0, 1], weight): weight 0 for a sample that has no data
// (off screen, or in the pixel's own texel), which is then left out of the average.
// biasR = bias R, and slopeBias a quarter of the pixel's slope (aoSlope): what the taps
// share comes in set up, and a tap has one return, no early ones, since SwiftShader
// hoists nothing out of the tap loop and runs every path with lanes masked anyway.
vec2 aoSampleOcclusion(float sDepth, vec4 clip, float pDepth, vec2 texels, ivec2 own, float biasR, float slopeBias) {
  vec2 uv = aoClipToUv(clip);
  float d = aoDepth(uv);
  // off-screen taps would read clamped edge texels and darken the border: no data. A tap
  // in this pixel's own texel re-reads this pixel's depth, which on a tilted plane lies
  // in front of the tap's true surface point: self-occlusion acne, so no data either
  bool data = aoOnScreen(uv) && ivec2(uv * texels) != own;
#if RANGE_TEST
  // learnopengl: in front of the tap, faded by how far the occluder is from the pixel;
  // a zero depth difference would divide by zero
  float range = smoothstep(0.0, 1.0, radius / max(abs(pDepth - d), 1e-6 * pDepth));
  float occ = d <= sDepth - biasR ? range : 0.0;
#else
  // thickness: the buffer's surface lies in front of the tap, and it is taken to be R
  // thick, so a surface more than R in front passes in front of the tap, not through it.
  // The nearest texel of a tilted plane lies up to half a texel's depth step in front of
  // the tap: acne at grazing angles, unless the bias grows with the slope. A quarter step
  // (measured: 1/8 already removes the acne of precision.spec, 1/2 costs 0.0025 RMSE)
  float diff = sDepth - d;
  float inFront = biasR + slopeBias * (cameraOrtho ? 1.0 : sDepth);
  float occ = diff > inFront && diff < radius ? 1.0 : 0.0;
#endif
  // the background never occludes
  return data ? vec2(aoIsBackground(d) ? 0.0 : occ, 1.0) : vec2(0.0);
}

// n taps along a ray: direction d, whose length l <= 1 scales the reach, tapped at
// l R m / n for m = 1..n. The ray is occluded if any tap is: a tap behind the depth
// buffer means the segment from p crossed a surface, and the nearer taps catch thin
// occluders that the segment leaves again. Projection is linear in homogeneous
// coordinates, so the taps' clip positions are stepped, not each multiplied out.
vec2 aoRayOcclusion(vec3 p, vec4 pClip, vec3 d, float pDepth, float slope, int n) {
  vec3 step = d * (radius / float(n));
  vec4 stepClip = cameraProjectionMatrix * vec4(step, 0.0);
  vec2 texels = noiseScale * 4.0;
  ivec2 own = ivec2(gl_FragCoord.xy);
  float biasR = bias * radius, slopeBias = 0.25 * slope;
  vec2 ray = vec2(0.0);
  for (int m = 1; m <= n; m++) ray = max(ray, aoSampleOcclusion(pDepth - step.z * float(m), pClip + stepClip * float(m), pDepth, texels, own, biasR, slopeBias));
  return ray;
}
