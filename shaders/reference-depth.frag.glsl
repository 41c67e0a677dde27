// Depth-buffer reference: K from the G-buffer alone, by marching cosine-weighted rays
// against the depth buffer (as bench/depth.ts does on the CPU). No screen-space estimator
// knows more than this buffer, so its distance to the ray-traced reference is their
// floor. Progressive: each frame adds `rays` rays per pixel to a running mean in .r
// (ray count in .g), ping-ponging between two RGBA32F targets.
#include "common/gbuffer.glsl"
#include "common/layers.glsl"

uniform sampler2D tAccum;
uniform float radius;
uniform float thickness;   // a step is occluded if the buffer lies in front of it by less than this
uniform int rays;
uniform int steps;
uniform uint frame;
uniform bool reset;        // the first frame of a new view: no previous sum
// BACK_LAYER (define, state backdepth): tBack is the back layer (GeometryPass.renderBack),
// 1/z of the nearest face behind the surface facing away and of the nearest facing the
// camera, 0 for none, and the thickness test reads it as the AO stages do: a surface
// reaches as common/layers.glsl says, and past its back face or sheet a hidden solid
// begins at its front, thickness deep
uniform sampler2D tBack;

in vec2 vUv;
layout(location = 0) out vec4 outAccum;

// lowbias32 (Wellons)
uint aoHash(uint x) {
  x ^= x >> 16; x *= 0x7feb352du; x ^= x >> 15; x *= 0x846ca68bu; x ^= x >> 16;
  return x;
}

// The buffer's surface under uv: its depth (.x, 0 where it gives no data) and how far in
// front of a point there it may lie while being that point's own surface (.y). The nearest
// texel of a tilted plane lies in front of a point just above the plane and would occlude
// every ray at its first step: interpolate 1/z (exact on a plane, .y 0) where the four
// texels agree within 5 %, else take the nearest texel, whose plane can lie up to 0.71 of
// its depth step per pixel (half a pixel in x and in y) in front of the point.
vec2 aoBufferSurface(vec2 uv) {
  vec2 size = vec2(textureSize(tDepth, 0));
  vec2 f = uv * size - 0.5;
  ivec2 i = ivec2(floor(f));
  vec2 a = f - floor(f);
  ivec2 hi = ivec2(size) - 1;
  float d00 = texelFetch(tDepth, clamp(i, ivec2(0), hi), 0).r;
  float d10 = texelFetch(tDepth, clamp(i + ivec2(1, 0), ivec2(0), hi), 0).r;
  float d01 = texelFetch(tDepth, clamp(i + ivec2(0, 1), ivec2(0), hi), 0).r;
  float d11 = texelFetch(tDepth, clamp(i + ivec2(1, 1), ivec2(0), hi), 0).r;
  float lo = min(min(d00, d10), min(d01, d11)), top = max(max(d00, d10), max(d01, d11));
  if (lo > 0.0 && top - lo <= 0.05 * lo) {
    return vec2(1.0 / mix(mix(1.0 / d00, 1.0 / d10, a.x), mix(1.0 / d01, 1.0 / d11, a.x), a.y), 0.0);
  }
  ivec2 t = clamp(ivec2(floor(uv * size)), ivec2(0), hi);
  // this pixel's own texel is the surface the ray leaves, read at a point off its plane
  // (a silhouette's ray behind it would be occluded by itself): no data, as for the AO
  // stages' taps
  if (t == ivec2(gl_FragCoord.xy)) return vec2(0.0);
  float d = texelFetch(tDepth, t, 0).r;
  if (aoIsBackground(d)) return vec2(0.0);
  vec3 q = aoViewPosition((vec2(t) + 0.5) / size, d);
  float slope = aoSlopeAt(q, aoNormal(uv), size.y);
  return vec2(d, 0.71 * slope * (cameraOrtho ? 1.0 : d));
}

float aoRandom(inout uint s) {
  s = aoHash(s);
  return float(s >> 8) / 16777216.0;
}

// The back layer's texel nearest uv as linear depths: (back face, hidden front), 0 for none
vec2 aoBackLayers(vec2 uv) {
  vec2 size = vec2(textureSize(tBack, 0));
  return aoBackDepths(texelFetch(tBack, clamp(ivec2(floor(uv * size)), ivec2(0), ivec2(size) - 1), 0).rg);
}

void main() {
  vec4 prev = reset ? vec4(0.0) : texture(tAccum, vUv);
  float depth = aoDepth(vUv);
  float open = float(rays);
  if (!aoIsBackground(depth)) {
    vec3 p = aoViewPosition(vUv, depth);
    vec3 n = aoNormal(vUv);
    // Duff et al.'s orthonormal basis: no degenerate axis for any unit n
    float sgn = n.z >= 0.0 ? 1.0 : -1.0;
    float a = -1.0 / (sgn + n.z), b = n.x * n.y * a;
    vec3 t1 = vec3(1.0 + sgn * n.x * n.x * a, sgn * b, -sgn * n.x);
    vec3 t2 = vec3(b, sgn + n.y * n.y * a, -n.y);
    uint seed = aoHash(uint(gl_FragCoord.x) + 65536u * uint(gl_FragCoord.y)) ^ aoHash(frame * 0x9e3779b9u);
    // start off the surface so a ray does not hit the pixel it leaves
    vec3 o = p + n * (1e-3 * radius);
    for (int k = 0; k < rays; k++) {
      float u = aoRandom(seed), v = aoRandom(seed), jitter = aoRandom(seed);
      float r = sqrt(u), phi = 6.2831853 * v;
      // max() keeps sqrt off negative rounding at u = 1
      vec3 dir = r * cos(phi) * t1 + r * sin(phi) * t2 + sqrt(max(0.0, 1.0 - u)) * n;
      for (int j = 0; j < steps; j++) {
        vec3 q = o + dir * (radius * (float(j) + jitter) / float(steps));
        vec2 uv = aoProject(q);
        // a ray that leaves the screen is open from there on
        if (!aoOnScreen(uv)) break;
        vec2 d = aoBufferSurface(uv);
        float z = -q.z;
        float diff = z - d.x;
        float reach = thickness;
        bool hidden = false;
#if BACK_LAYER
        vec2 layers = aoBackLayers(uv);
        // a back face or a sheet (common/layers.glsl), at least four of this march's steps
        reach = aoLayerReach(d.x, layers.x, layers.y, thickness, 4.0 * radius / float(steps));
        hidden = layers.y > 0.0 && z - layers.y > 1e-4 * z && z - layers.y < thickness;
#endif
        // 1e-4 of the depth: the rounding of a plane's interpolated depth is no occluder
        if ((!aoIsBackground(d.x) && diff > max(1e-4 * z, d.y) && diff < reach) || hidden) { open -= 1.0; break; }
      }
    }
  }
  float count = prev.g + float(rays);
  outAccum = vec4((prev.r * prev.g + open) / count, count, 0.0, 1.0);
}
