// SAAO blur stage (seed 2.3): one direction of a separable Gaussian (learnopengl's
// 9-tap bloom weights), drawn twice, horizontally then vertically. With `bilateral`,
// taps are weighted by geometry (common/bilateral.glsl).
#include "common/gbuffer.glsl"
#include "common/bilateral.glsl"

uniform sampler2D tAO;
uniform vec2 direction;   // one texel along x or y
uniform float weights[5];

in vec2 vUv;
layout(location = 0) out vec4 outAO;

void main() {
  float depth = aoDepth(vUv);
  if (bilateral && aoIsBackground(depth)) { outAO = vec4(1.0); return; }
  vec3 p = aoViewPosition(vUv, depth);
  vec3 n = aoNormal(vUv);
  float sum = weights[0] * texture(tAO, vUv).r;
  float wsum = weights[0];
  for (int i = 1; i < 5; i++) {
    for (int side = -1; side <= 1; side += 2) {
      vec2 uv = vUv + direction * float(i * side);
      float w = weights[i] * aoBlurWeight(p, n, uv);
      sum += w * texture(tAO, uv).r;
      wsum += w;
    }
  }
  outAO = vec4(sum / wsum);
}
