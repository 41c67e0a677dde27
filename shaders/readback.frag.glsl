// Readback: copies a texture into an RGBA32F target so the CPU can read exact floats
// (GLSL isnan is unreliable on ES 3.0, so NaN checks happen in JavaScript).
#include "common/gbuffer.glsl"
#include "common/upsample.glsl"

uniform sampler2D tSource;
uniform bool sourceFiltered; // tSource is bilinear-filtered (aoUpsample)
uniform bool asAO;   // AO: K upsampled to this size as the lighting reads it, background forced to 1

in vec2 vUv;
layout(location = 0) out vec4 outValue;

void main() {
  if (asAO) {
    float depth = aoDepth(vUv);
    outValue = vec4(aoIsBackground(depth) ? 1.0 : aoUpsample(tSource, sourceFiltered, vUv, depth));
    return;
  }
  outValue = texture(tSource, vUv);
}
