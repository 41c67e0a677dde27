// Readback: copies a texture into an RGBA32F target so the CPU can read exact floats
// (GLSL isnan is unreliable on ES 3.0, so NaN checks happen in JavaScript).
#include "common/gbuffer.glsl"
#include "common/upsample.glsl"

uniform sampler2D tSource;
// 0: the texture as stored (the texel under uv, whatever the texture's filter); 1 (AO):
// K upsampled to this size as the lighting reads it (SOURCE_READ, a define:
// ReadbackPass), background forced to 1; 2: the G-buffer's normal as stored, decoded
// where packed
uniform int mode;

in vec2 vUv;
layout(location = 0) out vec4 outValue;

void main() {
  if (mode == 2) {
    outValue = vec4(aoStoredNormal(vUv), 0.0);
    return;
  }
  if (mode == 1) {
    float depth = aoDepth(vUv);
    outValue = vec4(aoIsBackground(depth) ? 1.0 : SOURCE_READ(tSource, vUv, depth));
    return;
  }
  outValue = texelFetch(tSource, ivec2(vUv * vec2(textureSize(tSource, 0))), 0);
}
