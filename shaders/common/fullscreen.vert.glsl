// One triangle covering the screen (three's PlaneGeometry not needed): positions in clip space.
out vec2 vUv;

void main() {
  vUv = position.xy * 0.5 + 0.5;
  gl_Position = vec4(position.xy, 0.0, 1.0);
}
