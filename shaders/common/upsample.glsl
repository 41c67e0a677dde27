// Reading K at the render size from an AO texture, for the lighting and the readback.
// Which of these a texture needs is picked on the CPU (kReader, FullscreenPass.ts) and
// compiled in as a define naming the function: SwiftShader runs every side of a run-time
// test (a size test here cost the AO-off lighting 10 ms at 1280x720). All take the
// texture, the pixel's uv, its linear depth d and its surface key (aoSurfaceKey), and use
// what their texture holds. Needs common/gbuffer.glsl.

// scale of the edge weights, relative to this pixel's depth or key
#define UPSAMPLE_EDGE 0.02

// at the render size (or 1x1, a constant): the texel itself
float aoReadDirect(sampler2D tex, vec2 uv, float d, float key) {
  return texture(tex, uv).r;
}

// Any smaller size, K in r and its surface in g (x, as the texture holds it: depth or key):
// bilinear over the four nearest texels, each weighted by how well its g matches this
// pixel's x, so AO does not bleed across edges; one fetch per texel gives both.
float aoUpsampleNearby(sampler2D tex, vec2 uv, float x) {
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
    float wg = aoIsBackground(t.g) ? 0.0 : exp(-abs(t.g - x) / (UPSAMPLE_EDGE * x));
    sum += wb * wg * t.r;
    wsum += wb * wg;
  }
  // no neighbour on this surface (a one-pixel feature): take the nearest texel
  return wsum > 1e-4 ? sum / wsum : texture(tex, (i + 0.5 + step(0.5, a)) / size).r;
}

// an aoPack texture (depth in g)
float aoUpsampleBilateral(sampler2D tex, vec2 uv, float d, float key) {
  return aoUpsampleNearby(tex, uv, d);
}

// a moments texture (key in g) without bilinear filtering
float aoUpsampleKeyed(sampler2D tex, vec2 uv, float d, float key) {
  return aoUpsampleNearby(tex, uv, key);
}

// How far from the four texels' mean key, in deviations of their keys, the nearest
// texel's key can lie. A key of bilinear weight w lies within sqrt((1 - w) / w) of them,
// and the nearest texel weighs at least 1/4. The key of a pixel no texel holds (a
// silhouette's turned normal, a sliver one pixel wide) can lie past it, where the line
// runs out of K's range. Measured (1280x720, half against full-resolution K): 150
// touching spheres had 8 pixels over 0.4 darker, 5 of them at 0, now 3 and none; 25
// floating leaves 3 and 4 (SSAO, SAAO), now 2 and 1; the mean |dK| the same on them
// and on bunny, city, corner and rocks
#define UPSAMPLE_REACH 1.7320508

// A smaller bilinear-filtered texture of moments (aoPackMoments): one fetch gives their
// bilinear means over the four nearest texels, and K is fitted there as a linear function
// of the key (aoFitMoments, weighted as bilinear) and read at this pixel's key, held
// within the nearest texel's reach (UPSAMPLE_REACH).
float aoUpsampleMoments(sampler2D tex, vec2 uv, float d, float key) {
  vec4 m = texture(tex, uv);
  // rounding can leave E[x^2] - E[x]^2 below zero; the fit's tolerance keeps a plane's keys in
  float reach = UPSAMPLE_REACH * sqrt(max(m.w - m.y * m.y, 0.0)) + MOMENT_FIT * key;
  return aoFitMoments(m, clamp(key, m.y - reach, m.y + reach));
}
