// The thickness test's reach with the back layer (state backdepth), shared by the AO
// stages (common/occlusion.glsl) and the depth-buffer reference: how far behind its front
// the buffer's surface at depth d is taken to reach, given the back layer's nearest face
// behind it turned away from the camera (back) and the nearest facing it (front), linear
// depths, 0 for none. Needs common/select.glsl.
// - A back face behind the surface (back >= d) ends its solid: the surface reaches to it,
//   if nearer than thick, but at least `stride`: a ray through a solid thinner than its
//   taps' spacing has no tap inside it.
// - No back face, yet a front face behind: the surface ends no solid, a sheet over
//   something (a leaf above the ground), `stride` deep.
// - Neither: thick, as with one layer.
// Past either, the hidden solid begins at `front`, thick deep (the caller's test).
float aoLayerReach(float d, float back, float front, float thick, float stride) {
  float gap = back - d;
  float solid = max(step(0.0, gap), step(1e-30, front));
  return min(thick, max(stride, aoSelect(thick, max(gap, 0.0), solid)));
}
