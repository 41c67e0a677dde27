// Readback: copies a texture into an RGBA32F target so the CPU can read exact floats
// (GLSL isnan is unreliable on ES 3.0, so NaN checks happen in JavaScript).
#include "common/gbuffer.glsl"
#include "common/upsample.glsl"

uniform sampler2D tSource;
// 0: the texture as stored (the texel under uv, whatever the texture's filter); 1 (AO):
// K upsampled to this size as the lighting reads it (SOURCE_READ, a define:
// ReadbackPass), background forced to 1; 2: the source's texel as a G-buffer normal,
// decoded where packed
uniform int mode;

in vec2 vUv;
layout(location = 0) out vec4 outValue;

void main() {
  if (mode == 1) {
    float depth = aoDepth(vUv);
    outValue = vec4(aoIsBackground(depth) ? 1.0 : SOURCE_READ(tSource, vUv, depth, aoSurfaceKey(depth, aoNormal(vUv))));
    return;
  }
  vec4 t = texelFetch(tSource, ivec2(vUv * vec2(textureSize(tSource, 0))), 0);
  outValue = mode == 2 ? vec4(aoDecodeNormal(t), 0.0) : t;
}
