// Geometry stage (seed 2.2.1): view-space position and normal for the G-buffer.
// three's chunks add instancing, skinning, morph targets and vertex colours.
#include <common>
#include <batching_pars_vertex>
#include <morphtarget_pars_vertex>
#include <skinning_pars_vertex>
#include <color_pars_vertex>

out vec3 vViewPosition;
out vec3 vNormal;
out vec2 vUv;
#if PLANE_DEPTH
// the provoking vertex's plane, exact where the interpolation is not (geometry.frag.glsl, surfaceDepth)
flat out vec3 vFacePoint;
flat out vec3 vFaceNormal;
#endif
uniform mat3 mapTransform;  // the colour map's offset, repeat and rotation (its matrix, GeometryPass.standIn)
// MAP_CHANNEL (define, GeometryPass.standIn): the texture-coordinate set the map reads,
// as three's `channel` (glTF texCoord); three declares only `uv` for a ShaderMaterial
#if MAP_CHANNEL == 1
in vec2 uv1;
#define MAP_UV uv1
#elif MAP_CHANNEL == 2
in vec2 uv2;
#define MAP_UV uv2
#elif MAP_CHANNEL == 3
in vec2 uv3;
#define MAP_UV uv3
#else
#define MAP_UV uv
#endif

void main() {
  #include <batching_vertex>
  #include <color_vertex>
  #include <beginnormal_vertex>
  #include <morphinstance_vertex>
  #include <morphnormal_vertex>
  #include <skinbase_vertex>
  #include <skinnormal_vertex>
  #include <defaultnormal_vertex>
  #include <begin_vertex>
  #include <morphtarget_vertex>
  #include <skinning_vertex>
  #include <project_vertex>
  // a vertex exactly in the camera plane (clip w = 0) breaks the triangle's interpolation on SwiftShader (depth ~0, seen as background): nudge it behind
  float eps = 1e-6 * length(mvPosition.xy);
  if (abs(mvPosition.z) < eps) { mvPosition.z = eps; gl_Position = projectionMatrix * mvPosition; }
  vViewPosition = mvPosition.xyz;
  vNormal = transformedNormal;
#if PLANE_DEPTH
  vFacePoint = mvPosition.xyz;
  vFaceNormal = transformedNormal;
#endif
  vUv = (mapTransform * vec3(MAP_UV, 1.0)).xy;
}
