// SSAO stage (seed 2.2.2): hemisphere-kernel screen-space ambient occlusion after
// Crytek / learnopengl. Each kernel point, rotated into a per-pixel frame, is projected
// to the screen and counts as occluded when the depth buffer lies in front of it. With
// steps > 1 the sample count's taps are grouped into rays of `steps` taps each, marched out
// to the kernel point. K goes out as aoOutput (common/occlusion.glsl) writes it. With
// AO_UNROLL the rays and taps are straight-line code (OcclusionPass.update).
#include "common/gbuffer.glsl"
#include "common/occlusion.glsl"

uniform vec3 kernel[64];
// the kernels of pixels whose rays take fewer taps (adaptive): row t - 1 for t taps, its ray
// count in the first texel's w (SSAOPass)
uniform sampler2D tSpread;

in vec2 vUv;
layout(location = 0) out vec4 outAO;

void main() {
  float depth = aoDepth(vUv);
  if (aoIsBackground(depth)) { outAO = aoPackBackground(); return; }
  vec3 p = aoViewPosition(vUv, depth);
  vec3 n = aoNormal(vUv);
  mat3 tbn = aoNoiseFrame(vUv, n);
  int perRay = aoRayTaps(depth);
  AoMarch march = aoMarch(p, depth, n, perRay);
  vec2 sum = vec2(0.0);
#if AO_UNROLL
  // the rays' AO_RAY_CODE (unrollCalls): all of them, as straight-line code
#define AO_RAY(I) sum += aoRayOcclusion(march, tbn * kernel[I]);
  AO_RAY_CODE
#else
  int row = max(perRay, 1) - 1;
  int spread = perRay > 0 ? int(texelFetch(tSpread, ivec2(0, row), 0).w) : 0;
  for (int i = 0; i < spread; i++) sum += aoRayOcclusion(march, tbn * texelFetch(tSpread, ivec2(i, row), 0).xyz);
#endif
  // every tap off screen: no information, call it open rather than divide by zero
  float k = sum.y > 0.0 ? 1.0 - sum.x / sum.y : 1.0;
  outAO = aoOutput(k, depth, n);
}
