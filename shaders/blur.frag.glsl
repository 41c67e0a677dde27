// SSAO blur stage (seed 2.2.3): box blur over the 4x4 noise tile, so the 16 rotations
// of the noise texture average out exactly. With `bilateral`, taps are weighted by
// geometry (common/bilateral.glsl) so AO does not bleed across depth edges.
#include "common/gbuffer.glsl"
#include "common/bilateral.glsl"

uniform sampler2D tAO;
uniform vec2 texelSize;

in vec2 vUv;
layout(location = 0) out vec4 outAO;

void main() {
  float depth = aoDepth(vUv);
  if (bilateral && aoIsBackground(depth)) { outAO = vec4(1.0); return; }
  vec3 p = aoViewPosition(vUv, depth);
  vec3 n = aoNormal(vUv);
  float sum = 0.0, wsum = 0.0;
  for (int x = -2; x < 2; x++) {
    for (int y = -2; y < 2; y++) {
      vec2 uv = vUv + vec2(float(x), float(y)) * texelSize;
      float w = aoBlurWeight(p, n, uv);
      sum += w * texture(tAO, uv).r;
      wsum += w;
    }
  }
  // no tap on this surface (a lone pixel): keep the unblurred value rather than divide by zero
  outAO = vec4(wsum > 1e-6 ? sum / wsum : texture(tAO, vUv).r);
}
