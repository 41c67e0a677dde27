// One triangle covering the screen (three's PlaneGeometry not needed): positions in clip space.
out vec2 vUv;

void main() {
  vUv = position.xy * 0.5 + 0.5;
  // just in front of the far plane (window depth 1 - 2^-21): a masked stage's depth test
  // (GREATER, OcclusionPass.setMask) passes where the mask holds geometry, under it, and
  // fails on the background's 1; geometry's depth stays under 1 - 1e-4, as the far plane
  // lies half the scene's depth beyond it (App.fitClipPlanes); the other stages test no depth
  gl_Position = vec4(position.xy, 1.0 - exp2(-20.0), 1.0);
}
