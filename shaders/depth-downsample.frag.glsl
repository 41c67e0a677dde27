// Depth downsample: the linear depth at the AO target's size, for the AO stages' taps
// at half resolution. Each texel copies the full-resolution texel under its centre
// (aoGBufferTexel), the one the AO pixel's normal comes from, so the two agree exactly.
// Its depth is the geometry mask at this size: 0 on geometry, 1 on the background.
#include "common/gbuffer.glsl"

in vec2 vUv;
layout(location = 0) out vec4 outDepth;

void main() {
  float depth = texelFetch(tDepth, aoGBufferTexel(vUv), 0).r;
  outDepth = vec4(depth, 0.0, 0.0, 1.0);
  // the geometry mask (DepthDownsamplePass): the masked stages shade only where it is under 1
  gl_FragDepth = aoIsBackground(depth) ? 1.0 : 0.0;
}
