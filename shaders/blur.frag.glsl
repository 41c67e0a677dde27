// Blur stage, one direction of a separable kernel, drawn twice (horizontally, then
// vertically). SSAO (seed 2.2.3): a 4-tap box, so the two draws cover the 4x4 noise tile
// and its 16 rotations average out exactly. SAAO (seed 2.3): learnopengl's 9-tap
// Gaussian. With BILATERAL, taps are weighted by their distance to the centre's
// tangent plane (common/bilateral.glsl), so AO does not bleed across depth edges.
#include "common/gbuffer.glsl"
#include "common/bilateral.glsl"

uniform sampler2D tAO;
uniform vec2 direction;   // one texel along x or y
uniform bool last;        // the second draw: it writes moments for the upsample (aoPackMoments), the first aoPack
// the kernel (defines, BlurPass): BLUR_TAPS taps off the centre at BLUR_OFFSETS texels
// along `direction`, weighing BLUR_WEIGHTS, and the centre's weight BLUR_CENTRE
const float offsets[BLUR_TAPS] = BLUR_OFFSETS;
const float weights[BLUR_TAPS] = BLUR_WEIGHTS;

in vec2 vUv;
layout(location = 0) out vec4 outAO;

void main() {
  vec4 c = texture(tAO, vUv);
#if BILATERAL
  if (aoIsBackground(c.g)) { outAO = aoPackBackground(); return; }
#endif
  vec3 n = aoOctDecode(c.ba);
  vec4 plane = aoPlaneAlong(vUv, direction, aoViewPosition(vUv, c.g), n);
  float invTol = aoBlurInvTolerance(c.g);
  float sum = BLUR_CENTRE * c.r, wsum = BLUR_CENTRE;
  for (int i = 0; i < BLUR_TAPS; i++) {
    vec4 t = texture(tAO, vUv + direction * offsets[i]);
    float w = weights[i] * aoBlurWeight(plane, n, invTol, offsets[i], t);
    sum += w * t.r;
    wsum += w;
  }
  // the centre's weight keeps wsum > 0; its surface goes on with the blurred K
  float k = sum / wsum;
  outAO = last ? aoPackMoments(k, c.g) : vec4(k, c.gba);
}
