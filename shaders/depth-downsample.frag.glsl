// Depth downsample: the linear depth at the AO target's size, for the AO stages' taps
// at half resolution. Each texel copies the full-resolution texel under its centre
// (aoGBufferTexel), the one the AO pixel's normal comes from, so the two agree exactly.
#include "common/gbuffer.glsl"

in vec2 vUv;
layout(location = 0) out vec4 outDepth;

void main() {
  outDepth = vec4(texelFetch(tDepth, aoGBufferTexel(vUv), 0).r, 0.0, 0.0, 1.0);
}
