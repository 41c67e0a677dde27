// Reading K at the render size from an AO texture, for the lighting and the readback.
// Which of these a texture needs is picked on the CPU (kReader, FullscreenPass.ts) and
// compiled in as a define naming the function: SwiftShader runs every side of a run-time
// test (a size test here cost the AO-off lighting 10 ms at 1280x720). All take the
// texture, the pixel's uv and its linear depth d. Needs common/gbuffer.glsl.

// depth scale of the edge weights, relative to this pixel's depth
#define UPSAMPLE_EDGE 0.02
// depth scale under which the moment fit counts depths as one surface, relative to this
// pixel's depth. Measured (contract.spec, half-res against full-res K, city at 320x180):
// mean |dK| on edge / flat pixels 0.0435 / 0.0304 at 0.02, 0.0415 / 0.0286 at 0.01,
// 0.0408 / 0.0278 at 0.005, 0.0406 / 0.0280 at 0.0025; the four-texel upsample 0.0406 / 0.0294
#define UPSAMPLE_FIT 0.005

// at the render size (or 1x1, a constant): the texel itself
float aoReadDirect(sampler2D tex, vec2 uv, float d) {
  return texture(tex, uv).r;
}

// Any smaller size, K and its surface's depth in rg (aoPack, aoPackMoments): bilinear
// over the four nearest texels, each weighted by how well its depth matches this
// pixel's, so AO does not bleed across depth edges; one fetch per texel gives both.
float aoUpsampleBilateral(sampler2D tex, vec2 uv, float d) {
  vec2 size = vec2(textureSize(tex, 0));
  vec2 f = uv * size - 0.5;
  vec2 i = floor(f);
  vec2 a = f - i;
  float sum = 0.0, wsum = 0.0;
  for (int k = 0; k < 4; k++) {
    vec2 o = vec2(float(k & 1), float(k >> 1));
    vec2 t = texture(tex, (clamp(i + o, vec2(0.0), size - 1.0) + 0.5) / size).rg;
    float wb = mix(1.0 - a.x, a.x, o.x) * mix(1.0 - a.y, a.y, o.y);
    // a texel over the background (depth 0) or another surface would bleed across the edge
    float wg = aoIsBackground(t.g) ? 0.0 : exp(-abs(t.g - d) / (UPSAMPLE_EDGE * d));
    sum += wb * wg * t.r;
    wsum += wb * wg;
  }
  // no neighbour on this surface (a one-pixel feature): take the nearest texel
  return wsum > 1e-4 ? sum / wsum : texture(tex, (i + 0.5 + step(0.5, a)) / size).r;
}

// A smaller bilinear-filtered texture of moments (aoPackMoments: K, d, K d, d^2): one
// fetch gives their bilinear means over the four nearest texels, and K is fitted there as
// a linear function of depth (least squares, weighted as bilinear) and read at this
// pixel's depth. Two surfaces, as at an edge or a silhouette on the background (K 1,
// depth 0), are fitted exactly, so neither bleeds into the other; depths within a few
// UPSAMPLE_FIT of each other count as one surface, whose K is interpolated.
float aoUpsampleMoments(sampler2D tex, vec2 uv, float d) {
  vec4 m = texture(tex, uv);
  // rounding can leave E[d^2] - E[d]^2 below zero
  float variance = max(m.w - m.y * m.y, 0.0);
  float e = UPSAMPLE_FIT * d;
  // a depth so small that e^2 underflows would divide by zero
  float slope = (m.z - m.x * m.y) / max(variance + e * e, 1e-30);
  // past the four texels' depths the line leaves K's range
  return clamp(m.x + slope * (d - m.y), 0.0, 1.0);
}
