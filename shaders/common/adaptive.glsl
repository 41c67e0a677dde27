// Adaptive tap count, shared by the AO stages and the samples view (needs
// common/gbuffer.glsl): fewer taps where the radius R covers few pixels on screen, none
// where it covers less than one, since then every tap lands in the pixel itself.
uniform float radius;        // R, world units
uniform bool adaptive;
uniform float viewHeight;    // AO target height, pixels

// R projected to pixels at a linear depth
float aoRadiusPixels(float depth) {
  float scale = cameraProjectionMatrix[1][1] * 0.5 * viewHeight;
  // depth 0 is the background; keep the divide finite
  return radius * scale / (cameraOrtho ? 1.0 : max(depth, 1e-20));
}

// Taps to take: two per pixel of projected radius (one per pixel cost 0.003 RMSE on the
// city view in the benchmark), between minTaps and maxTaps.
int aoTaps(float depth, int maxTaps, int minTaps) {
  if (!adaptive) return maxTaps;
  float px = aoRadiusPixels(depth);
  if (px < 1.0) return 0;
  // a huge projected radius would overflow int(): clamp in float first
  return clamp(int(ceil(2.0 * min(px, 1024.0))), minTaps, maxTaps);
}
