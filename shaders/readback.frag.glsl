// Readback: copies a texture into an RGBA32F target so the CPU can read exact floats
// (GLSL isnan is unreliable on ES 3.0, so NaN checks happen in JavaScript).
#include "common/gbuffer.glsl"

uniform sampler2D tSource;
uniform bool asAO;   // AO: red channel, background forced to K = 1

in vec2 vUv;
layout(location = 0) out vec4 outValue;

void main() {
  vec4 v = texture(tSource, vUv);
  outValue = asAO ? vec4(aoIsBackground(aoDepth(vUv)) ? 1.0 : v.r) : v;
}
