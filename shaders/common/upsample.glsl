// depth scale of the edge weights, relative to this pixel's depth
#define UPSAMPLE_EDGE 0.02
// a filtered depth this close to the pixel's (relative) means no edge among the four
#define UPSAMPLE_SAME 0.005

// Reads K at full resolution from an AO texture of any size (half resolution or full):
// bilinear over the four nearest AO texels, each weighted by how well the depth of its
// surface (the AO target's g, aoPack) matches this pixel's, so AO does not bleed across
// depth edges; one fetch per texel gives both. At the G-buffer's size (or 1x1, a
// constant) it returns the texel itself. d: this pixel's linear depth; `filtered`: the
// texture is bilinear-filtered, so where the filtered depth is this pixel's (the four
// texels lie on its surface) one fetch is the answer, and only edges take four.
// Needs common/gbuffer.glsl.
float aoUpsample(sampler2D tex, bool filtered, vec2 uv, float d) {
  ivec2 texels = textureSize(tex, 0);
  vec2 l = texture(tex, uv).rg;
  if (texels == textureSize(tNormal, 0) || texels == ivec2(1)) return l.x;
  if (filtered && abs(l.y - d) <= UPSAMPLE_SAME * d) return l.x;
  vec2 size = vec2(texels);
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
