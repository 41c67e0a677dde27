// Geometry stage (seed 2.2.1): fills the G-buffer in one pass with three render targets.
#include "common/gbuffer.glsl"
uniform vec3 albedo;
uniform float specular;
uniform sampler2D map;
// USE_MAP (define, GeometryPass): the material has a colour map. A uniform flag cost the
// map's fetch on every pixel without one, since SwiftShader runs the untaken side too:
// the geometry pass took 29.3 / 41.5 / 31.2 ms at 1280x720 with it, 25.1 / 34.5 / 27.2
// without (bunny, city, corner; a second run 37.6 / 31.7 / 27.8 against 34.8 / 29.8 / 27.9)
uniform float opacity;
uniform float alphaCut;     // the material's alphaTest: a texel of the map less opaque is cut out
// NORMAL_PACKED (define, GeometryPass.standIn): the normal target is RGBA8
// (GeometryPass.setPrecision), as in common/gbuffer.glsl
// ALPHA_CUT (define): the material cuts out (alphaTest > 0), as foliage does
// USE_COLOR (three's define, vertexColors): vertex colours multiply the colour
// FLAT_NORMALS (define, GeometryPass.standIn): the material's flatShading, the face's normal
// instead of the vertices' (not three's FLAT_SHADED, which the stand-in does not set)

// BACK_LAYER (define, GeometryPass.renderBack): the back layer instead, drawn with both
// sides of every face and MAX blending, behind the G-buffer's surface only: in R 1/z of
// the nearest face there that faces away from the camera (a solid's far side, which ends
// the solid the G-buffer's surface begins), in G 1/z of the nearest one that faces the
// camera (the front of a solid hidden behind); 0 where there is none
// SIDE_BACK (define): the material shows its faces' back sides (BackSide), so its solid
// lies on their front sides

// CAMERA_ORTHO (define, GeometryPass.standIn): the camera is orthographic
// PLANE_DEPTH (define, GeometryPass.standIn): the mesh's faces may reach far past the
// screen (reachesPastScreen, src/screenBounds.ts): the depth from their plane (surfaceDepth)
// viewRay and cameraProjectionMatrix (common/gbuffer.glsl): GeometryPass's, for the
// pixel's view ray and gl_FragDepth
uniform vec2 targetSize;   // the G-buffer's size in pixels, for this pixel's uv

in vec3 vViewPosition;
in vec3 vNormal;
in vec2 vUv;
#include <color_pars_fragment>

#if BACK_LAYER
layout(location = 0) out vec4 gBack;    // RG float: 1/z of the nearest back face and front face behind, 0 for none
#else
layout(location = 0) out vec4 gDepth;   // R32F linear depth
layout(location = 1) out vec4 gNormal;  // view-space normal: RGBA8 octahedral (NORMAL_PACKED), else xyz of RGBA16F/32F
layout(location = 2) out vec4 gAlbedo;  // RGBA8 albedo, specular strength in alpha
#endif

#if PLANE_DEPTH
flat in vec3 vFacePoint;
flat in vec3 vFaceNormal;

// This pixel's depth: where its view ray meets the plane through p of the face normal f
// (unnormalised), written to the depth test too. SwiftShader interpolates a triangle that
// reaches far past the screen with a skewed plane: a 2e4-wide ground's depth read 3.8 %
// too deep at 640x360 (a 2e3 one 1.4 % off), and meshes sunk into it showed through it, yet
// the interpolated position is still an affine mix of the vertices, so on the face's
// plane, and only off the pixel's ray. On any other triangle the two agree; without
// PLANE_DEPTH, the interpolated depth. From 1e5 wide on (2e4 at 160x90), every pixel of
// such a triangle reads one vertex's values: then the provoking vertex's own plane (exact
// for a flat face).
float surfaceDepth(vec3 p, vec3 f) {
  // the pixel's view ray: its points at depth 0 and 1 (the eye, or the orthographic view plane)
  vec2 uv = gl_FragCoord.xy / targetSize;
  vec3 origin = aoViewPosition(uv, 0.0);
  vec3 dir = aoViewPosition(uv, 1.0) - origin;
  float t = dot(f, p - origin) / dot(f, dir);
  // a face seen edge-on (its depth ill-conditioned), or no face normal (a zero-area
  // triangle, or a collapsed interpolation: all pixels one point, 0 / 0) would send the
  // depth anywhere: the provoking vertex's plane instead
  if (!(t > 0.5 * -p.z && t < 2.0 * -p.z)) t = dot(vFaceNormal, vFacePoint - origin) / dot(vFaceNormal, dir);
  // that plane behind the eye, edge-on or without a normal too: the interpolated depth
  if (!(t > 0.0 && t < 3.4e38)) {
    gl_FragDepth = gl_FragCoord.z;
    return -p.z;
  }
  mat4 m = cameraProjectionMatrix;
  gl_FragDepth = 0.5 + 0.5 * (m[3][2] - m[2][2] * t) / (m[3][3] - m[2][3] * t);
  return t;
}
#else
float surfaceDepth(vec3 p, vec3 f) {
  return -p.z;
}
#endif

void main() {
  vec4 a = vec4(albedo, opacity);
#if USE_MAP
  a *= texture(map, vUv);
#endif
#if defined(USE_COLOR) || defined(USE_COLOR_ALPHA)
  a *= vColor;
#endif
#if ALPHA_CUT
  if (a.a < alphaCut) discard;
#endif
#if BACK_LAYER
  // behind the G-buffer's surface only: the depth test (GREATER against the G-buffer's
  // depth buffer, GeometryPass.makeStandIn) drops that surface and all in front of it
  float z = surfaceDepth(vViewPosition, cross(dFdx(vViewPosition), dFdy(vViewPosition)));
  bool away = SIDE_BACK == 1 ? gl_FrontFacing : !gl_FrontFacing;
  // the nearest of each kind has the largest 1/z: MAX blending keeps it (the depth test
  // passes every fragment behind the surface, writing none)
  gBack = away ? vec4(1.0 / z, 0.0, 0.0, 0.0) : vec4(0.0, 1.0 / z, 0.0, 0.0);
#else
  vec3 n = vNormal;
  // the face's normal, towards the camera on either side of the face
  vec3 faceted = cross(dFdx(vViewPosition), dFdy(vViewPosition));
  // the face's normal with flatShading (FLAT_NORMALS), and where the vertex normal is
  // missing, zero-length or NaN (n != n), which would poison every later stage
  bool face = !(dot(n, n) > 1e-12) || FLAT_NORMALS == 1;
  if (face) n = faceted;
  // a zero-area triangle has no face normal either: face the camera
  n = dot(n, n) > 1e-24 ? normalize(n) : vec3(0.0, 0.0, 1.0);
  // a vertex normal on the far side of its face (a back face of a double-sided surface,
  // the inside of a room, or a mesh whose normals point inwards) would put the hemisphere
  // inside the surface, all occluded: flipped to the viewer's side, where the face's
  // normal is (a sphere and a knot with inward normals read RMSE 0.32 against 0.036)
  if (dot(n, faceted) < 0.0) n = -n;
  gDepth = vec4(surfaceDepth(vViewPosition, faceted), 0.0, 0.0, 1.0);
#if NORMAL_PACKED
  gNormal = vec4(aoPackNormal(n), 0.0);
#else
  gNormal = vec4(n, 0.0);
#endif
  gAlbedo = vec4(a.rgb, specular);
#endif
}
