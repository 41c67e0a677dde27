// Adaptive tap count, shared by the AO stages and the samples view (needs
// common/gbuffer.glsl): shorter marches where the radius R covers few pixels on screen,
// none where it covers less than one, since then every tap lands in the pixel itself.
uniform float radius;        // R, world units
uniform bool adaptive;
uniform float viewHeight;    // AO target height, pixels

// R projected to pixels at a linear depth
float aoRadiusPixels(float depth) {
  return aoProjectedPixels(radius, viewHeight, depth);
}

// Taps per ray of `steps`: about one per projected pixel of R (a finer march re-reads
// the same texels), at least one, none where R covers less than a pixel.
int aoSteps(float depth, int steps) {
  if (!adaptive) return steps;
  float px = aoRadiusPixels(depth);
  if (px < 1.0) return 0;
  // a huge projected radius would overflow int(): clamp in float first
  return clamp(int(ceil(min(px, 1024.0))), 1, steps);
}
