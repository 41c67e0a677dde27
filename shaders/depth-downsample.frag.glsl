// Depth downsample: the linear depth at the AO target's size, for the AO stages' taps
// at half resolution. Each texel copies the full-resolution texel under its centre
// (aoGBufferTexel), the one the AO pixel's normal comes from, so the two agree exactly.
// Its depth is the geometry mask at this size: 0 on geometry, 1 on the background.
// BACK_LAYER (define, state backdepth): the back layer (GeometryPass.renderBack) of the
// same texel goes out in .g (the back face behind the surface) and .b (the front face
// behind it), as linear depths, 0 for none, so the AO taps read all three in one fetch.
#include "common/gbuffer.glsl"
uniform sampler2D tBack;

in vec2 vUv;
layout(location = 0) out vec4 outDepth;

void main() {
  ivec2 texel = aoGBufferTexel(vUv);
  float depth = texelFetch(tDepth, texel, 0).r;
#if BACK_LAYER
  outDepth = vec4(depth, aoBackDepths(texelFetch(tBack, texel, 0).rg), 1.0);
#else
  outDepth = vec4(depth, 0.0, 0.0, 1.0);
#endif
  // the geometry mask (DepthDownsamplePass): the masked stages shade only where it is under 1
  gl_FragDepth = aoIsBackground(depth) ? 1.0 : 0.0;
}
