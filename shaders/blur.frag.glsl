// Blur stage, one direction of a separable kernel, drawn twice (horizontally, then
// vertically). SSAO (seed 2.2.3): a 4-tap box, so the two draws cover the 4x4 noise tile
// and its 16 rotations average out exactly. SAAO (seed 2.3): learnopengl's 9-tap
// Gaussian. With `bilateral`, taps are weighted by geometry (common/bilateral.glsl) so
// AO does not bleed across depth edges.
#include "common/gbuffer.glsl"
#include "common/bilateral.glsl"

uniform sampler2D tAO;
uniform vec2 direction;   // one texel along x or y
uniform float offsets[9]; // in texels along `direction`
uniform float weights[9];
uniform int taps;

in vec2 vUv;
layout(location = 0) out vec4 outAO;

void main() {
  vec4 surface = aoSurface(vUv);
  if (bilateral && aoIsBackground(surface.w)) { outAO = aoPack(1.0, 0.0); return; }
  vec3 p = aoViewPosition(vUv, surface.w);
  vec3 n = surface.xyz;
  float sum = 0.0, wsum = 0.0;
  for (int i = 0; i < taps; i++) {
    vec2 uv = vUv + direction * offsets[i];
    // the centre is on its own surface: weight 1 without a fetch
    float w = weights[i] * (offsets[i] == 0.0 ? 1.0 : aoBlurWeight(p, n, uv));
    sum += w * texture(tAO, uv).r;
    wsum += w;
  }
  // the centre's weight keeps wsum > 0
  outAO = aoPack(sum / wsum, surface.w);
}
