// Lighting stage (seed 2.2.4): deferred Blinn-Phong with one point light; the AO factor
// K^power multiplies the ambient term. Also draws the debug views.
// VIEW and SPLIT are defines, so each view compiles to a program of its own: SwiftShader
// runs the untaken side of a branch on a uniform with its lanes masked off, and the
// views' branches cost 23 % of this pass when `view` was a uniform (measured at 1280x720).
#include "common/gbuffer.glsl"
#include "common/adaptive.glsl"
#include "common/upsample.glsl"

// VIEW: 0 lit, 1 AO (K, linear), 2 normal, 3 depth, 4 albedo, 5 error, 6 samples
// SPLIT: 1 when the split view shows tCompare right of `split`
// BACKDROP: 1 when three has drawn the scene's background texture first (LightingPass): the sky is left to it
// REFERENCE_SWEEP: 1 while the error view's ray-traced reference has pixels without rays (its first sweep)
// WRITE_DEPTH: 1 when three draws points, lines or sprites over this view (OverlayPass): the canvas gets the scene's depth
uniform sampler2D tAlbedo;
uniform sampler2D tMask;        // the G-buffer's depth buffer (1 where no geometry was drawn)
uniform sampler2D tAO;
uniform sampler2D tReference;   // ray-traced K, for the error view
uniform int referenceParts;     // its texels are in this many parts: rank r of the sweep order in part r mod referenceParts (ReferencePart)
uniform int referenceKnown[REFERENCE_PARTS]; // per part, how many of its texels, in its order, have rays (ReferenceAO.known)
uniform sampler2D tCompare;     // K of the split view's right side
uniform float split;            // divider as a fraction of the width
uniform int steps;            // the samples view: the method's taps per ray
uniform vec3 lightPosition;   // view space
uniform vec3 lightColor;
uniform float lightLinear;
uniform float lightQuadratic;
uniform float ambient;
uniform float power;
uniform float shininess;
uniform float depthMax;
uniform vec3 sky;              // what the view shows where there is no geometry, sRGB-encoded (LightingPass)

in vec2 vUv;
layout(location = 0) out vec4 outColor;

vec3 linearToSrgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
}

// K as the view shows it: this method's, or the compared one's right of the divider, on
// the surface of depth `depth` and normal n. AO_READ and COMPARE_READ (defines,
// LightingPass): the common/upsample.glsl function that reads each at this size (kReader)
float viewK(float depth, vec3 n) {
  float key = aoSurfaceKey(depth, n);
#if SPLIT == 1
  if (vUv.x > split) return COMPARE_READ(tCompare, vUv, depth, key);
#endif
  return AO_READ(tAO, vUv, depth, key);
}

#if REFERENCE_SWEEP
// the rank of texel (x, y), row 0 at the top, in the order the reference traces a size.x x
// size.y image: SweepOrder.rank (src/reference.ts), coarse grids first
int sweepRank(int x, int y, ivec2 size) {
  // the stride of its level: the lowest set bit of either coordinate, at most the coarsest
  int bits = x | y;
  int s = bits == 0 ? SWEEP_STRIDE : min(bits & -bits, SWEEP_STRIDE);
  int gw = (size.x + s - 1) / s, gx = x / s, gy = y / s;
  if (s == SWEEP_STRIDE) return gy * gw + gx;
  // after the coarser grid's points, in pairs of rows: the even row's odd columns, then the odd row
  int coarser = ((size.x + 2 * s - 1) / (2 * s)) * ((size.y + 2 * s - 1) / (2 * s));
  int halfRow = gw / 2;
  return coarser + (gy / 2) * (halfRow + gw) + ((gy & 1) == 0 ? (gx - 1) / 2 : halfRow + gx);
}
#endif

void main() {
#if WRITE_DEPTH == 1
  // before any return: a fragment that writes gl_FragDepth must write it on every path
  gl_FragDepth = texture(tMask, vUv).r;
#endif
  float depth = aoDepth(vUv);
#if BACKDROP == 1
  if (aoIsBackground(depth)) discard;
#else
  if (aoIsBackground(depth)) { outColor = vec4(sky, 1.0); return; }
#endif
#if VIEW == 1
  outColor = vec4(vec3(viewK(depth, aoNormal(vUv))), 1.0);
#elif VIEW == 2
  outColor = vec4(aoNormal(vUv) * 0.5 + 0.5, 1.0);
#elif VIEW == 3
  // depthMax = 0 (an empty scene) would divide by zero
  outColor = vec4(vec3(1.0 - clamp(depth / max(depthMax, 1e-20), 0.0, 1.0)), 1.0);
#elif VIEW == 4
  outColor = vec4(linearToSrgb(texture(tAlbedo, vUv).rgb), 1.0);
#elif VIEW == 5
  // a pixel the reference's first sweep has not reached reads K = 1 for want of rays, and
  // K - 1 would show as error: the method's K there in mid greys, which no error colour is
  // (each has a channel at 1), until it has rays
  float k = viewK(depth, aoNormal(vUv));
#if REFERENCE_SWEEP
  ivec2 size = textureSize(tReference, 0);
  ivec2 texel = ivec2(vUv * vec2(size));
  int rank = sweepRank(texel.x, size.y - 1 - texel.y, size);
  if (rank / referenceParts >= referenceKnown[rank % referenceParts]) { outColor = vec4(vec3(0.25 + 0.5 * k), 1.0); return; }
#endif
  // signed error K - K_ref on [-0.5, 0.5]: blue too dark, white exact, red too bright
  float e = clamp((k - texture(tReference, vUv).r) * 2.0, -1.0, 1.0);
  outColor = vec4(e < 0.0 ? vec3(1.0 + e, 1.0 + e, 1.0) : vec3(1.0, 1.0 - e, 1.0 - e), 1.0);
#elif VIEW == 6
  // taps per pixel as a fraction of the most: black none, blue few, through green and yellow, red all
  float t = float(aoSteps(depth, steps)) / float(max(steps, 1));
  vec3 hue = clamp(abs(fract(vec3(0.66 * (1.0 - t)) + vec3(1.0, 2.0 / 3.0, 1.0 / 3.0)) * 6.0 - 3.0) - 1.0, 0.0, 1.0);
  outColor = vec4(t == 0.0 ? vec3(0.0) : hue, 1.0);
#else
  vec3 n = aoNormal(vUv);
  float k = viewK(depth, n);
  vec4 albedo = texture(tAlbedo, vUv);
  vec3 p = aoViewPosition(vUv, depth);
  vec3 toLight = lightPosition - p;
  float dist = length(toLight);
  vec3 l = toLight / max(dist, 1e-20);
  vec3 v = normalize(-p);
  vec3 h = normalize(l + v);
  // pow(0, 0) is undefined in GLSL: K is in [0, 1], keep it off zero
  float ao = pow(max(k, 1e-6), power);
  vec3 color = ambient * albedo.rgb * ao;
  float attenuation = 1.0 / (1.0 + lightLinear * dist + lightQuadratic * dist * dist);
  color += max(dot(n, l), 0.0) * albedo.rgb * lightColor * attenuation;
  // pow(0, shininess) at n.h = 0 is fine; a negative base is undefined, hence the max
  color += pow(max(dot(n, h), 0.0), shininess) * albedo.a * lightColor * attenuation;
  outColor = vec4(linearToSrgb(color), 1.0);
#endif
}
